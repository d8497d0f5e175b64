#pragma once
// Tracking obstacles seen from above (thesis §4.6): one Kalman filter per obstacle
// over its planar pose and its linear and angular velocity, so that the planner's
// time-parameterised map can extrapolate each obstacle by what was estimated.
//
// - Motion model: constant velocity and yaw rate, driven by white acceleration
//   noise (the discretised Wiener process acceleration model).
// - Measurements: a blob's centroid and orientation. A blob's major axis defines its
//   orientation only up to `orientation_period` (pi for a bar or a rectangle), so the
//   orientation innovation is wrapped to half that period either side. Its noise
//   grows as the blob's elongation falls, and a square gives position only.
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
  // Of the oriented box the blob fills, metres. Its elongation says how sure the
  // orientation is: a square's (the default) gives none (see min_anisotropy).
  double half_length = 0.05, half_width = 0.05;
  // The blob's outline (convex, counter-clockwise) in the detection's frame: origin at
  // the centroid, x along the orientation. Empty: the box above stands for it.
  Polygon outline;
};

struct ObstacleTrackerOptions {
  double position_sigma = 0.01;        // measurement noise, metres
  double orientation_sigma = 0.03;     // radians, for a bar (see ObstacleDetection)
  double acceleration_sigma = 0.5;     // process noise, m/s^2
  double angular_acceleration_sigma = 0.3;  // rad/s^2 (blades and carts keep their rates)
  double initial_speed_sigma = 1.0;    // m/s, of a new track's unknown velocity
  double initial_yaw_rate_sigma = 3.0;  // rad/s
  double orientation_period = 3.14159265358979323846;  // blob orientation ambiguity
  // A detection whose box is less elongated than this, (L^2 - W^2) / (L^2 + W^2) of
  // its half sides (0.2: L / W under 1.22), gives no orientation: a square's axis is
  // noise. Above it the orientation noise is orientation_sigma over that ratio.
  double min_anisotropy = 0.2;
  double gate = 13.8;                  // chi-square, 3 DoF (99.7 %)
  int confirm_hits = 3;
  int drop_misses = 5;
  double top = 0.5;                    // height given to tracked obstacles, metres
  // A track whose linear velocity is within this chi-square (2 DoF, 99 %) of zero does
  // not move in the map, and one whose yaw rate is within the 1-DoF gate does not
  // turn: the noise in a standing marker's velocity estimate, or in a blade's
  // drift, would otherwise move it by centimetres over a plan of many steps.
  double still_gate = 9.21, still_turn_gate = 6.63;
  // Map outlines are grown by this, metres: a blob's edge pixels blend with the floor
  // and fall short of the colour thresholds, so what was seen is a little smaller than
  // the marker.
  double outline_margin = 0;
};

struct ObstacleTrack {
  int id = 0;
  // (x, y, yaw, vx, vy, yaw rate) at `time`, and its covariance.
  Eigen::Matrix<double, 6, 1> state = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  double time = 0;
  double half_length = 0, half_width = 0;  // smoothed box size
  Polygon outline;                          // the last detection's, in the track's frame
  int hits = 0, misses = 0;
  bool confirmed = false;
  // Seen whole at least once. A track started from a cut-off blob has its centre in
  // the wrong place; its first whole view restarts it there instead of correcting it
  // (which would read the jump as a velocity).
  bool whole = true;
  // Its footprint at its current estimate: the outline, or the box.
  Polygon footprint() const;
};

class ObstacleTracker {
 public:
  // Refuses non-positive noises, gate, counts and period, naming the option.
  explicit ObstacleTracker(ObstacleTrackerOptions options = {});

  // One frame's detections at `time` (seconds, increasing). `hidden` is the floor the
  // robot's body hides from the camera (obstacle permanence, §4.3):
  // - tracks whose footprint meets it are not missed: a standing one keeps its last
  //   estimate, a moving one goes on as predicted, until it comes out, but only in
  //   the motion its map obstacle has (a velocity or yaw rate not told from zero,
  //   see still_gate, moves it not at all);
  // - detections that meet it are cut off, so they correct no position. One over a
  //   track keeps it alive, corrects its orientation if both are bars (a cut-off bar
  //   still shows its axis) and widens a standing track's outline to cover what it
  //   shows; one over no track is something new, partly seen, and starts a track.
  // Refuses a time that goes back and non-finite detections.
  void update(double time, const std::vector<ObstacleDetection>& detections, const Polygon* hidden = nullptr);

  const std::vector<ObstacleTrack>& tracks() const { return tracks_; }
  // Confirmed tracks as obstacles (their outlines, or boxes) for a TimedMap whose
  // clock is the tracker's: each pose is moved back to time 0 along its estimated
  // motion, so poseAt(t) extrapolates it. A velocity or yaw rate not told from zero
  // (see still_gate) is zero.
  std::vector<Obstacle> obstacles() const { return obstacles(options_.outline_margin); }
  // The same with outlines grown by `margin` instead (0: as seen), for a planner's
  // last resort when the margin leaves it no safe step.
  std::vector<Obstacle> obstacles(double margin) const;
  bool translates(const ObstacleTrack& track) const;
  bool turns(const ObstacleTrack& track) const;
  bool standsStill(const ObstacleTrack& track) const { return !translates(track) && !turns(track); }

 private:
  void predict(ObstacleTrack& track, double time) const;
  void correct(ObstacleTrack& track, const ObstacleDetection& detection) const;
  void correctOrientation(ObstacleTrack& track, const ObstacleDetection& detection) const;
  // Innovation (position, wrapped orientation) and its covariance for a pair.
  Eigen::Vector3d innovation(const ObstacleTrack& track, const ObstacleDetection& detection) const;
  Eigen::Matrix3d innovationCovariance(const ObstacleTrack& track, const ObstacleDetection& detection) const;
  Eigen::Matrix3d measurementNoise(const ObstacleDetection& detection) const;
  bool oriented(const ObstacleDetection& detection) const;
  double orientationSigma(const ObstacleDetection& detection) const;  // of an oriented one
  static void hold(ObstacleTrack& track, const ObstacleTrack& last_seen);
  void keepStill(ObstacleTrack& track, const ObstacleTrack& last_seen) const;
  static Polygon inTrackFrame(const ObstacleTrack& track, const ObstacleDetection& detection);
  static Polygon footprint(const ObstacleDetection& detection);
  ObstacleTrack born(double time, const ObstacleDetection& detection, int id) const;

  ObstacleTrackerOptions options_;
  std::vector<ObstacleTrack> tracks_;
  double time_ = -1e300;
  int next_id_ = 1;
};

}  // namespace sensable::maps
