#pragma once
// The overhead camera's back half (thesis 4.2-4.3, 4.6): blobs of the class masks to
// the world. A blob's centroid is undistorted and mapped through the homography of
// the plane it lies on (the floor for obstacles and the goal, the backpack height for
// the robot's two markers); its major axis is mapped the same way for orientation and
// size. The robot's pose comes from its two markers (back to front), the goal from its
// marker, and obstacle blobs feed an ObstacleTracker. The robot's body hides the floor
// under it: blobs there are the robot's own, and tracks there keep their last estimate.
#include <Eigen/Geometry>

#include <optional>
#include <vector>

#include "engine/geometry/camera.h"
#include "engine/geometry/ground_plane.h"
#include "engine/maps/obstacle_tracker.h"
#include "engine/maps/planar.h"
#include "engine/perception/blobs.h"

namespace sensable::perception {

struct OverheadLocaliserConfig {
  geometry::CameraModel camera;     // the overhead camera, with its distortion
  Eigen::Isometry3d world_to_camera = Eigen::Isometry3d::Identity();
  int robot_front = 0, robot_back = 1, goal = 2;  // class indices (mask bits)
  std::vector<int> obstacles;       // classes whose blobs are obstacles
  double marker_height = 1.0;       // the backpack markers above the floor, metres
  double body_half_length = 0.3, body_half_width = 0.25;  // the robot seen from above, metres
  int min_area = 12;                // pixels; smaller blobs are noise
  maps::ObstacleTrackerOptions tracker;
};

struct OverheadObservation {
  std::optional<maps::Pose2> robot;
  std::optional<Eigen::Vector2d> goal;
  std::vector<maps::ObstacleDetection> obstacles;  // this frame's, outside the robot's body
};

class OverheadLocaliser {
 public:
  // Refuses a bad camera or pose, class indices outside [0, 8) and non-positive sizes.
  explicit OverheadLocaliser(OverheadLocaliserConfig config);

  // One frame's masks at `time`: measures, then updates the obstacle tracks.
  OverheadObservation update(double time, const MaskView& masks);
  const maps::ObstacleTracker& tracker() const { return tracker_; }
  // The robot's body where it was last seen (empty before the first sighting).
  const maps::Polygon& body() const { return body_; }

  // A blob on the floor or at the markers' height, in the world: centroid,
  // orientation, box.
  maps::ObstacleDetection toWorld(const Blob& blob, bool on_markers) const;

 private:
  OverheadLocaliserConfig config_;
  geometry::GroundPlane floor_, markers_;  // the planes z = 0 and z = marker_height
  maps::ObstacleTracker tracker_;
  maps::Polygon body_;
};

}  // namespace sensable::perception
