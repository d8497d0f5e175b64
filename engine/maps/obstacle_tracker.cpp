#include "engine/maps/obstacle_tracker.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "engine/core/error.h"

namespace sensable::maps {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix36 = Eigen::Matrix<double, 3, 6>;

Matrix36 measurementMatrix() {
  Matrix36 h = Matrix36::Zero();
  h(0, 0) = h(1, 1) = h(2, 2) = 1;
  return h;
}

// The angle in (-period / 2, period / 2].
double wrapPeriod(double angle, double period) {
  double a = std::fmod(angle, period);
  if (a > period / 2) a -= period;
  if (a <= -period / 2) a += period;
  return a;
}

void requirePositive(double value, const char* name) {
  if (!(value > 0) || !std::isfinite(value)) throw InputError("obstacle tracker", name, "must be positive and finite");
}

}  // namespace

ObstacleTracker::ObstacleTracker(ObstacleTrackerOptions options) : options_(options) {
  const ObstacleTrackerOptions& o = options_;
  requirePositive(o.position_sigma, "position_sigma");
  requirePositive(o.orientation_sigma, "orientation_sigma");
  requirePositive(o.acceleration_sigma, "acceleration_sigma");
  requirePositive(o.angular_acceleration_sigma, "angular_acceleration_sigma");
  requirePositive(o.initial_speed_sigma, "initial_speed_sigma");
  requirePositive(o.initial_yaw_rate_sigma, "initial_yaw_rate_sigma");
  requirePositive(o.orientation_period, "orientation_period");
  requirePositive(o.gate, "gate");
  requirePositive(o.top, "top");
  if (o.confirm_hits < 1) throw InputError("obstacle tracker", "confirm_hits", "must be at least 1");
  if (o.drop_misses < 1) throw InputError("obstacle tracker", "drop_misses", "must be at least 1");
}

void ObstacleTracker::predict(ObstacleTrack& t, double time) const {
  const double dt = time - t.time;
  if (dt <= 0) return;
  Matrix6 f = Matrix6::Identity();
  f(0, 3) = f(1, 4) = f(2, 5) = dt;
  // White acceleration: per axis, [dt^4/4, dt^3/2; dt^3/2, dt^2] times its variance.
  Matrix6 q = Matrix6::Zero();
  const double a2 = options_.acceleration_sigma * options_.acceleration_sigma;
  const double w2 = options_.angular_acceleration_sigma * options_.angular_acceleration_sigma;
  for (int axis = 0; axis < 3; ++axis) {
    const double v = axis < 2 ? a2 : w2;
    q(axis, axis) = v * dt * dt * dt * dt / 4;
    q(axis, axis + 3) = q(axis + 3, axis) = v * dt * dt * dt / 2;
    q(axis + 3, axis + 3) = v * dt * dt;
  }
  t.state = f * t.state;
  t.covariance = f * t.covariance * f.transpose() + q;
  t.time = time;
}

Eigen::Vector3d ObstacleTracker::innovation(const ObstacleTrack& t, const ObstacleDetection& d) const {
  return {d.position.x() - t.state(0), d.position.y() - t.state(1),
          wrapPeriod(d.orientation - t.state(2), options_.orientation_period)};
}

Eigen::Matrix3d ObstacleTracker::measurementNoise() const {
  Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
  r(0, 0) = r(1, 1) = options_.position_sigma * options_.position_sigma;
  r(2, 2) = options_.orientation_sigma * options_.orientation_sigma;
  return r;
}

Eigen::Matrix3d ObstacleTracker::innovationCovariance(const ObstacleTrack& t) const {
  const Matrix36 h = measurementMatrix();
  return h * t.covariance * h.transpose() + measurementNoise();
}

void ObstacleTracker::correct(ObstacleTrack& t, const ObstacleDetection& d) const {
  const Matrix36 h = measurementMatrix();
  const Eigen::Matrix3d s = innovationCovariance(t);
  const Eigen::Matrix<double, 6, 3> gain = t.covariance * h.transpose() * s.inverse();
  t.state += gain * innovation(t, d);
  // Joseph form: stays symmetric and positive definite over long runs.
  const Matrix6 i_kh = Matrix6::Identity() - gain * h;
  t.covariance = i_kh * t.covariance * i_kh.transpose() + gain * measurementNoise() * gain.transpose();
  t.state(2) = wrapAngle(t.state(2));
  // The box's size, smoothed: blobs of a partly hidden obstacle shrink for a frame.
  t.half_length += 0.3 * (d.half_length - t.half_length);
  t.half_width += 0.3 * (d.half_width - t.half_width);
}

void ObstacleTracker::update(double time, const std::vector<ObstacleDetection>& detections, const Polygon* hidden) {
  if (!std::isfinite(time)) throw InputError("obstacle tracker", "time", "must be finite");
  if (time < time_) throw InputError("obstacle tracker", "time", "went back from " + std::to_string(time_) + " to " + std::to_string(time));
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const ObstacleDetection& d = detections[i];
    if (!d.position.allFinite() || !std::isfinite(d.orientation) || !(d.half_length >= 0) || !(d.half_width >= 0))
      throw InputError("obstacle tracker", "detection " + std::to_string(i), "has a non-finite or negative value");
  }
  time_ = time;
  std::vector<Vector6> last_seen;  // for tracks that turn out hidden
  for (ObstacleTrack& t : tracks_) last_seen.push_back(t.state), predict(t, time);

  // Global nearest neighbour: all gated pairs, cheapest first.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t ti = 0; ti < tracks_.size(); ++ti) {
    const Eigen::Matrix3d s = innovationCovariance(tracks_[ti]);
    const Eigen::LDLT<Eigen::Matrix3d> solver(s);
    for (std::size_t di = 0; di < detections.size(); ++di) {
      const Eigen::Vector3d v = innovation(tracks_[ti], detections[di]);
      const double distance = v.dot(solver.solve(v));
      if (distance <= options_.gate) pairs.emplace_back(distance, ti, di);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> track_taken(tracks_.size(), false), detection_taken(detections.size(), false);
  for (const auto& [distance, ti, di] : pairs) {
    if (track_taken[ti] || detection_taken[di]) continue;
    track_taken[ti] = detection_taken[di] = true;
    ObstacleTrack& t = tracks_[ti];
    correct(t, detections[di]);
    ++t.hits, t.misses = 0;
    t.confirmed = t.confirmed || t.hits >= options_.confirm_hits;
  }
  for (std::size_t ti = 0; ti < tracks_.size(); ++ti) {
    if (track_taken[ti]) continue;
    ObstacleTrack& t = tracks_[ti];
    if (hidden && contains(*hidden, last_seen[ti].head<2>()))
      t.state.head<3>() = last_seen[ti].head<3>();  // where it was last seen, not where it would have drifted
    else
      ++t.misses;
  }
  std::erase_if(tracks_, [&](const ObstacleTrack& t) { return t.misses >= options_.drop_misses; });

  // Births: the pose as seen, the velocity unknown.
  for (std::size_t di = 0; di < detections.size(); ++di) {
    if (detection_taken[di]) continue;
    const ObstacleDetection& d = detections[di];
    ObstacleTrack t;
    t.id = next_id_++;
    t.time = time;
    t.state << d.position.x(), d.position.y(), wrapAngle(d.orientation), 0, 0, 0;
    t.covariance.setZero();
    t.covariance.diagonal() << std::pow(options_.position_sigma, 2), std::pow(options_.position_sigma, 2),
        std::pow(options_.orientation_sigma, 2), std::pow(options_.initial_speed_sigma, 2),
        std::pow(options_.initial_speed_sigma, 2), std::pow(options_.initial_yaw_rate_sigma, 2);
    t.half_length = d.half_length, t.half_width = d.half_width;
    t.hits = 1;
    t.confirmed = options_.confirm_hits <= 1;
    tracks_.push_back(t);
  }
}

std::vector<Obstacle> ObstacleTracker::obstacles() const {
  std::vector<Obstacle> out;
  for (const ObstacleTrack& t : tracks_) {
    if (!t.confirmed) continue;
    const Vector6& x = t.state;
    // Back to time 0 along the estimated motion: poseAt(t.time) is the estimate.
    const Pose2 at_zero{x(0) - x(3) * t.time, x(1) - x(4) * t.time, wrapAngle(x(2) - x(5) * t.time)};
    Obstacle o = Obstacle::box("track " + std::to_string(t.id), std::max(t.half_length, 1e-3), std::max(t.half_width, 1e-3),
                               options_.top, at_zero);
    o.velocity = {x(3), x(4)};
    o.angular_velocity = x(5);
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace sensable::maps
