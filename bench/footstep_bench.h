#pragma once
// `sensable bench footstep`: planning time, expansions per second and plan cost for a
// 20-30-step plan through an obstacle room (ASIMO) and for the stair approach
// (HRP-2, terrain from a top-down render of the stairs scene), against plain A*
// with an admissible heuristic (the optimal cost) in the same run. The thesis's
// planner took about 1 s for such plans.
#include <string>

namespace sensable::bench {

struct FootstepBenchOptions {
  int runs = 15;             // timed plans per case (medians reported)
  double budget = 0.05;      // the anytime planner's budget per plan, seconds
  double optimal_budget = 60;  // plain A*'s budget for the reference cost
  // Both planners' lattice: coarser than the planner's default (0.01 m, 72 bins), since
  // plain A* at that one takes about a minute on the room and does not finish on the stairs.
  double lattice = 0.03;
  int yaw_bins = 36;
  bool euclidean = false;    // the anytime planner's heuristic: Euclidean instead of Dijkstra
  double weight = 0;         // > 0: plain weighted A* with this weight instead of the anytime search
  double anytime_weight = 0, anytime_step = 0;  // > 0: the anytime search's first weight and its step down
  std::string device;        // for the stairs' height map
  std::string json_path = "footstep_bench.json";
};

int runFootstepBench(const FootstepBenchOptions& options);

}  // namespace sensable::bench
