#pragma once
// The overhead camera's back half (thesis 4.2-4.3, 4.6): blobs of the class masks to
// the world. A blob's centroid is undistorted and mapped through the homography of
// the plane it lies on (the floor for obstacles and the goal, the backpack height for
// the robot's two markers); its major axis is mapped the same way for orientation and
// size. The robot's pose comes from its two markers (back to front), the goal from its
// marker, and obstacle blobs feed an ObstacleTracker. The robot's body, a box up to
// body_height, hides the floor under it and, seen in perspective, a shadow beyond it:
// the tracker is told that region, in which blobs are cut off and tracks keep their
// last estimate.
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
  // Their centres' distance apart, metres; a pair further from it than a quarter is
  // not the robot (0: unchecked). Marker blobs that touch the image border are cut
  // off and never used.
  double marker_separation = 0;
  double body_half_length = 0.3, body_half_width = 0.25;  // the robot seen from above, metres
  double body_height = 1.2;         // its top; the markers may sit lower (a backpack)
  int min_area = 12;                // pixels; smaller blobs are noise
  maps::ObstacleTrackerOptions tracker;
};

struct OverheadObservation {
  std::optional<maps::Pose2> robot;
  std::optional<Eigen::Vector2d> goal;
  std::vector<maps::ObstacleDetection> obstacles;  // this frame's, whole or cut off by the body
};

class OverheadLocaliser {
 public:
  // Refuses a bad camera or pose, class indices outside [0, 8) and non-positive sizes.
  explicit OverheadLocaliser(OverheadLocaliserConfig config);

  // One frame's masks at `time`: measures, then updates the obstacle tracks.
  OverheadObservation update(double time, const MaskView& masks);
  const maps::ObstacleTracker& tracker() const { return tracker_; }
  // The floor the robot's body hides, where it was last seen (empty before the first
  // sighting): the footprint and the shadow of its top, cast from the camera centre.
  const maps::Polygon& body() const { return body_; }
  maps::Polygon hiddenFloor(const maps::Pose2& robot) const;

  // A blob on the floor or at the markers' height, in the world: centroid,
  // orientation, box.
  maps::ObstacleDetection toWorld(const Blob& blob, bool on_markers) const;

 private:
  OverheadLocaliserConfig config_;
  geometry::GroundPlane floor_, markers_;  // the planes z = 0 and z = marker_height
  Eigen::Vector3d camera_centre_;
  maps::ObstacleTracker tracker_;
  maps::Polygon body_;
};

}  // namespace sensable::perception
