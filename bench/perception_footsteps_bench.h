#pragma once
// `sensable bench perception-footsteps`: thesis ch. 8's scenarios (scenes/walk/), each
// planned perception-aware and unaware from the same start to the same goal, and with
// the covariance term in place of the thesis's occlusion term. Per side: the plan's
// steps, what its steps cost in visibility, occlusion and predicted deviation (the
// same measures for every side), the time to the first plan (median over runs), and
// the closed loop along the plan (head_camera_walk.h): frames lost by the tracker,
// its mean confidence and the final foot error, beside the thesis's figures.
#include <string>
#include <vector>

#include "bench/head_camera_walk.h"

namespace sensable::bench {

struct PerceptionFootstepsOptions {
  std::vector<std::string> scenarios;  // walking scenario files; empty: the thesis's five in scenes/walk/
  int runs = 5;
  bool closed_loop = true;   // walk each plan with the head camera and the real tracker
  HeadCameraWalkOptions walk;
  std::string device;
  std::string json_path = "perception_footsteps.json";
};

// The thesis's scenario files.
std::vector<std::string> thesisViewScenarios();

int runPerceptionFootstepsBench(const PerceptionFootstepsOptions& options);

}  // namespace sensable::bench
