#pragma once
// `sensable bench perception-footsteps`: thesis ch. 8's scenarios (scenes/walk/), each
// planned perception-aware and unaware from the same start to the same goal, and with
// the covariance term in place of the thesis's occlusion term. Per side: the plan's
// steps, what its steps cost in visibility, occlusion and predicted deviation (the
// same measures for every side), and the time to the first plan (median over runs),
// beside the thesis's figures.
#include <string>
#include <vector>

namespace sensable::bench {

struct PerceptionFootstepsOptions {
  std::vector<std::string> scenarios;  // walking scenario files; empty: the thesis's five in scenes/walk/
  int runs = 5;
  std::string device;
  std::string json_path = "perception_footsteps.json";
};

// The thesis's scenario files.
std::vector<std::string> thesisViewScenarios();

int runPerceptionFootstepsBench(const PerceptionFootstepsOptions& options);

}  // namespace sensable::bench
