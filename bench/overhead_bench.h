#pragma once
// `sensable bench overhead`: the overhead camera's segmentation (GPU: YUV boxes,
// opening, closing) and blob search (CPU) against the same pipeline in OpenCV on the
// same cores (inRange, morphologyEx, connectedComponentsWithStats per class), on a
// synthetic marker frame, medians over repeated frames, with per-pass GPU times.
#include <string>
#include <utility>
#include <vector>

namespace sensable::bench {

struct OverheadBenchOptions {
  std::vector<std::pair<int, int>> sizes = {{640, 480}, {1024, 768}};
  int frames = 30;       // timed frames per size (after 3 warm-up frames)
  int open_radius = 1, close_radius = 1;
  int cv_threads = 0;    // 0: all cores
  std::string device;
  std::string json_path = "overhead_bench.json";
};

int runOverheadBench(const OverheadBenchOptions& options);

}  // namespace sensable::bench
