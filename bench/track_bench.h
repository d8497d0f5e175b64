#pragma once
// `sensable bench track`: the tracker's per-subtask times, laid out like thesis
// Table 6.1, on a rendered sequence of the white stairs at several frame sizes; then
// the real ViSP cube sequence beside ViSP's own edge tracker.
#include <string>
#include <utility>
#include <vector>

namespace sensable::bench {

struct TrackBenchOptions {
  std::vector<std::pair<int, int>> sizes = {{640, 480}, {1024, 768}};
  int frames = 60;
  int target_nodes = 337;  // the thesis's Table 6.1 case
  bool visp_cube = true;  // the real cube sequence, ours beside ViSP
  // Node counts to aim for, one stairs run each at the first size, instead of the
  // usual cases: the fixed cost and per-node slope of ours and of ViSP, fitted.
  std::vector<int> sweep;
  // Our tracker's settings (tools/tracker_defaults.yaml's format); empty: the built-in
  // defaults. ViSP keeps its own.
  std::string tracker_config;
  std::string device;
  std::string json_path = "track_bench.json";
};

int runTrackBench(const TrackBenchOptions& options);

}  // namespace sensable::bench
