#pragma once
// `sensable bench soak`: whether long runs leak. The tracker follows a rendered
// sequence of the white stairs (there and back along the semicircle, looped) for
// many frames, and the ASIMO room walk replans its footsteps many times (whole runs
// of the scenario one after another, on the simulated clock at 10,000 expansions a
// second, until at least that many replans). The process's resident memory
// and the GPU allocator's totals are sampled at fixed intervals; after a warm-up
// (the first tenth of each phase) RSS must grow by under 1 MiB and GPU memory by
// nothing.
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace sensable::bench {

struct SoakOptions {
  long frames = 100'000;    // tracker frames
  long replans = 10'000;    // footstep replans
  long frame_every = 1000;  // a sample every this many frames
  long replan_every = 100;  // and replans
  int width = 640, height = 480;
  std::string device;
  std::string json_path = "soak.json";
};

struct SoakSample {
  long count = 0;  // frames or replans so far
  double rss_mib = 0;
  double gpu_in_use_mib = 0, gpu_reserved_mib = 0;
  std::size_t gpu_blocks = 0, gpu_allocations = 0;
};

struct SoakPhase {
  std::string name;  // "tracker" or "footstep replans"
  std::vector<SoakSample> samples;
  // Samples taken where the work holds no memory of its own beyond what it always
  // holds: every tracker sample; for the replans, each sample between two walk runs,
  // when a run's maps, plans and search memory are gone (inside a run the planner
  // keeps its largest search's memory for reuse, and RSS moves by 20 MiB with it).
  std::vector<SoakSample> settled;
  // The growth of the settled samples after a warm-up of their first tenth (at least
  // one): the median of their last tenth above the median of their first tenth.
  double rss_growth_mib() const;
  double gpu_growth_mib() const;  // in use or reserved, the larger
  bool passed() const;            // under 1 MiB of RSS, no GPU memory
  std::size_t warmUp() const { return std::max<std::size_t>(1, settled.size() / 10); }
};

struct SoakReport {
  std::vector<SoakPhase> phases;
  bool passed() const;
};

// Runs both phases, printing a line per sample and a table at the end, and writes
// the samples as JSON to options.json_path.
SoakReport runSoak(const SoakOptions& options);

}  // namespace sensable::bench
