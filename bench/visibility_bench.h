#pragma once
// `sensable bench visibility`: the visibility engine's time per candidate viewpoint,
// single and in batches, at the query resolutions planners use, beside the thesis's
// 0.6-2 ms per configuration (one occlusion query each, §7.6, §8.5), and its largest
// difference from the dense CPU reference on the same candidates.
#include <string>
#include <utility>
#include <vector>

namespace sensable::bench {

struct VisibilityBenchOptions {
  // scene file (in scenes/ unless a path) and target object
  std::vector<std::pair<std::string, std::string>> scenes = {
      {"stairs_brick.json", "stairs"}, {"cupboard.json", "can"}, {"table_top.json", "cube"}};
  std::vector<int> batches = {1, 16, 256, 1024};
  std::vector<std::pair<int, int>> sizes = {{160, 120}, {320, 240}};
  int runs = 5;            // timed evaluations per case (median reported)
  int checked = 64;        // candidates per case compared with the reference
  int samples = 0;         // cells per grid; 0: the engine's default
  std::string device;
  std::string json_path = "visibility_bench.json";
};

int runVisibilityBench(const VisibilityBenchOptions& options);

}  // namespace sensable::bench
