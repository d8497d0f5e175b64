#pragma once
// The visibility tests' hand-checkable case: a 1 m square target on the floor, half
// shaded by a plane 1 m above its x > 0 half, seen by a 160x120 camera (f = 100 px)
// looking straight down.
#include <Eigen/Geometry>

#include "engine/render/scene.h"
#include "engine/visibility/visibility.h"

namespace sensable::test {

inline render::Scene squareScene() {
  return render::parseScene(R"({"objects": [
    {"name": "target", "shape": {"type": "plane", "size": [1, 1]}},
    {"name": "shade", "shape": {"type": "plane", "size": [0.5, 1]}, "pose": {"translation": [0.25, 0, 1]}}]})",
                            "square.json", ".");
}

// A camera `height` above the origin looking straight down (image x along world x).
inline Eigen::Isometry3d lookingDown(double height) {
  Eigen::Isometry3d cam_T_world = Eigen::Isometry3d::Identity();
  cam_T_world.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  cam_T_world.translation() = Eigen::Vector3d(0, 0, height);
  return cam_T_world;
}

inline visibility::VisibilityQuery downQuery(int target) {
  visibility::VisibilityQuery query;
  query.camera.width = 160;
  query.camera.height = 120;
  query.camera.fx = query.camera.fy = 100;
  query.camera.cx = 79.5;
  query.camera.cy = 59.5;
  query.target = target;
  return query;
}

}  // namespace sensable::test
