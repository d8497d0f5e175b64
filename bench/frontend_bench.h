#pragma once
// `sensable bench frontend`: the GPU front end against the OpenCV CPU pipeline
// (cvtColor, remap, GaussianBlur, Canny) on the same frames, same parameters, same cores.
#include <string>
#include <vector>

namespace sensable::bench {

struct FrontendBenchOptions {
  std::vector<std::pair<int, int>> sizes = {{640, 480}, {1024, 768}};
  int frames = 50;                 // timed frames per case (after 3 warm-up frames)
  std::string format = "i420";     // camera format fed to both pipelines
  double sigma = 1.0, low = 30, high = 90;
  int hysteresis_rounds = 10;      // FrontendConfig::hysteresis_rounds
  int cv_threads = 0;              // 0: all cores (cv::setNumThreads default)
  std::string device;              // Vulkan device override
  std::string json_path = "frontend_bench.json";
  std::string dot_path;            // when set, the compiled frame graph (last case) as Graphviz
  std::string cube_dir = "/usr/share/visp-images-data/ViSP-images/mbt/cube";
};

// Runs every case, prints the table to stdout and writes JSON; returns 0 on success.
int runFrontendBench(const FrontendBenchOptions& options);

}  // namespace sensable::bench
