#pragma once
// `sensable bench init`: GPU SIFT per subtask (thesis Table 6.2) beside cv::SIFT on the
// same image and cores, at several sizes.
#include <string>
#include <utility>
#include <vector>

namespace sensable::bench {

struct InitBenchOptions {
  std::vector<std::pair<int, int>> sizes = {{640, 480}, {1024, 768}};
  int runs = 15;              // timed runs per case, ours and OpenCV's alternating (medians reported)
  bool upsample = true;       // cv::SIFT's default doubled first octave, for both
  std::string image;          // gray input resized to each size; empty: the ViSP cube's first frame
  int trials = 100;           // random-pose initialisations per scene (0: SIFT tables only)
  int views = 0;              // model views per object; 0: each case's own (stairs 16, box 12)
  std::string device;
  std::string json_path = "init_bench.json";
};

int runInitBench(const InitBenchOptions& options);

}  // namespace sensable::bench
