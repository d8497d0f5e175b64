#pragma once
// The names of perception-aware planning's view terms and what the robot must keep
// in view: plain data, free of the GPU, for the files that describe a task (walking
// scenarios) as well as view_task.h, which makes the terms.
#include <Eigen/Core>

#include <optional>
#include <string>

namespace sensable::planners {

enum class ViewTerm { Visibility, Occlusion, Covariance };
std::optional<ViewTerm> viewTermNamed(const std::string& name);  // "visibility", "occlusion", "covariance"
const char* name(ViewTerm term);

struct ViewTask {
  std::string target;                 // an object of the scene
  std::optional<Eigen::Vector3d> aim; // the point the head centres; default: the target's bounds' centre
  bool low_cost_on_target = false;
  int query_width = 160, query_height = 120;  // the occlusion camera's pixels
  double covariance_limit = 0.02;     // metres of predicted deviation that cost the most
};

}  // namespace sensable::planners
