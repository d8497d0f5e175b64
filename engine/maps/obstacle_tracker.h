#pragma once
// Tracking obstacles seen from above (thesis §4.6): one Kalman filter per obstacle
// over its planar pose and its linear and angular velocity, so that the planner's
// time-parameterised map can extrapolate each obstacle by what was estimated.
//
// - Motion model: constant velocity and yaw rate, driven by white acceleration
//   noise (the discretised Wiener process acceleration model).
// - Measurements: a blob's centroid and orientation. A blob's major axis defines its
//   orientation only up to `orientation_period` (pi for a bar or a rectangle), so the
//   orientation innovation is wrapped to half that period either side.
// - Data association: global nearest neighbour. Detection-track pairs are taken in
//   order of Mahalanobis distance, within a chi-square gate.
// - Life cycle: a detection no track takes starts a tentative track. It is confirmed
//   after `confirm_hits` updates, and dropped after `drop_misses` frames without a
//   detection, so obstacles appear and disappear.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "engine/maps/obstacle.h"

namespace sensable::maps {

struct ObstacleDetection {
  Eigen::Vector2d position{0, 0};  // centroid, world frame, metres
  double orientation = 0;          // major axis, radians (any multiple of the period is the same)
  double half_length = 0.05, half_width = 0.05;  // of the oriented box the blob fills, metres
};

struct ObstacleTrackerOptions {
  double position_sigma = 0.01;        // measurement noise, metres
  double orientation_sigma = 0.03;     // radians
  double acceleration_sigma = 0.5;     // process noise, m/s^2
  double angular_acceleration_sigma = 0.3;  // rad/s^2 (blades and carts keep their rates)
  double initial_speed_sigma = 1.0;    // m/s, of a new track's unknown velocity
  double initial_yaw_rate_sigma = 3.0;  // rad/s
  double orientation_period = 3.14159265358979323846;  // blob orientation ambiguity
  double gate = 13.8;                  // chi-square, 3 DoF (99.7 %)
  int confirm_hits = 3;
  int drop_misses = 5;
  double top = 0.5;                    // height given to tracked obstacles, metres
};

struct ObstacleTrack {
  int id = 0;
  // (x, y, yaw, vx, vy, yaw rate) at `time`, and its covariance.
  Eigen::Matrix<double, 6, 1> state = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  double time = 0;
  double half_length = 0, half_width = 0;  // smoothed box size
  int hits = 0, misses = 0;
  bool confirmed = false;
};

class ObstacleTracker {
 public:
  // Refuses non-positive noises, gate, counts and period, naming the option.
  explicit ObstacleTracker(ObstacleTrackerOptions options = {});

  // One frame's detections at `time` (seconds, increasing). Tracks inside `hidden`
  // (the robot's body, seen from above) are not missed: their last estimate stands
  // until they come out (obstacle permanence, §4.3). Refuses a time that goes back
  // and non-finite detections.
  void update(double time, const std::vector<ObstacleDetection>& detections, const Polygon* hidden = nullptr);

  const std::vector<ObstacleTrack>& tracks() const { return tracks_; }
  // Confirmed tracks as boxes for a TimedMap whose clock is the tracker's: each pose
  // is moved back to time 0 along its estimated motion, so poseAt(t) extrapolates it.
  std::vector<Obstacle> obstacles() const;

 private:
  void predict(ObstacleTrack& track, double time) const;
  void correct(ObstacleTrack& track, const ObstacleDetection& detection) const;
  // Innovation (position, wrapped orientation) and its covariance for a pair.
  Eigen::Vector3d innovation(const ObstacleTrack& track, const ObstacleDetection& detection) const;
  Eigen::Matrix3d innovationCovariance(const ObstacleTrack& track) const;
  Eigen::Matrix3d measurementNoise() const;

  ObstacleTrackerOptions options_;
  std::vector<ObstacleTrack> tracks_;
  double time_ = -1e300;
  int next_id_ = 1;
};

}  // namespace sensable::maps
