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
  if (!(o.min_anisotropy > 0 && o.min_anisotropy < 1)) throw InputError("obstacle tracker", "min_anisotropy", "must be in (0, 1)");
  requirePositive(o.gate, "gate");
  requirePositive(o.top, "top");
  requirePositive(o.still_gate, "still_gate");
  requirePositive(o.still_turn_gate, "still_turn_gate");
  if (!(o.outline_margin >= 0) || !std::isfinite(o.outline_margin))
    throw InputError("obstacle tracker", "outline_margin", "must be finite and not negative");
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

constexpr double kHalfPi = 1.57079632679489661923;  // an unknown axis: anywhere in the half turn

// An unoriented detection measures position only: no orientation innovation, and a
// variance so large that the filter takes nothing from it.
constexpr double kUnmeasured = 1e8;

Eigen::Vector3d ObstacleTracker::innovation(const ObstacleTrack& t, const ObstacleDetection& d) const {
  return {d.position.x() - t.state(0), d.position.y() - t.state(1),
          oriented(d) ? wrapPeriod(d.orientation - t.state(2), options_.orientation_period) : 0.0};
}

// A blob's major axis is only as sure as the blob is elongated: the axis angle of
// the second moments moves with noise over the difference of their eigenvalues, so
// its error grows as 1 / anisotropy, (L^2 - W^2) / (L^2 + W^2) of the box's half
// sides. Below min_anisotropy the axis is noise (a square's turns anywhere frame to
// frame) and carries no orientation: taken at face value it made standing square
// markers spin, and lose their tracks every few frames.
bool ObstacleTracker::oriented(const ObstacleDetection& d) const {
  const double l2 = d.half_length * d.half_length, w2 = d.half_width * d.half_width;
  return l2 + w2 > 0 && std::abs(l2 - w2) >= options_.min_anisotropy * (l2 + w2);
}

double ObstacleTracker::orientationSigma(const ObstacleDetection& d) const {
  const double l2 = d.half_length * d.half_length, w2 = d.half_width * d.half_width;
  return options_.orientation_sigma * (l2 + w2) / std::abs(l2 - w2);
}

Eigen::Matrix3d ObstacleTracker::measurementNoise(const ObstacleDetection& d) const {
  Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
  r(0, 0) = r(1, 1) = options_.position_sigma * options_.position_sigma;
  r(2, 2) = oriented(d) ? std::pow(orientationSigma(d), 2) : kUnmeasured;
  return r;
}

Eigen::Matrix3d ObstacleTracker::innovationCovariance(const ObstacleTrack& t, const ObstacleDetection& d) const {
  const Matrix36 h = measurementMatrix();
  return h * t.covariance * h.transpose() + measurementNoise(d);
}

void ObstacleTracker::correct(ObstacleTrack& t, const ObstacleDetection& d) const {
  const Matrix36 h = measurementMatrix();
  const Eigen::Matrix3d s = innovationCovariance(t, d), r = measurementNoise(d);
  const Eigen::Matrix<double, 6, 3> gain = t.covariance * h.transpose() * s.inverse();
  t.state += gain * innovation(t, d);
  // Joseph form: stays symmetric and positive definite over long runs.
  const Matrix6 i_kh = Matrix6::Identity() - gain * h;
  t.covariance = i_kh * t.covariance * i_kh.transpose() + gain * r * gain.transpose();
  t.state(2) = wrapAngle(t.state(2));
  // The box's size, smoothed: blobs of a partly hidden obstacle shrink for a frame.
  t.half_length += 0.3 * (d.half_length - t.half_length);
  t.half_width += 0.3 * (d.half_width - t.half_width);
  t.outline = inTrackFrame(t, d);
}

// A cut-off bar still shows its axis: an orientation-only update (gated at 1 DoF,
// 99 %) for a bar-shaped track seen as a bar-shaped blob.
void ObstacleTracker::correctOrientation(ObstacleTrack& t, const ObstacleDetection& d) const {
  constexpr double kBar = 3;  // length over width
  if (d.half_length < kBar * d.half_width || t.half_length < kBar * t.half_width || !oriented(d)) return;
  const double innovation = wrapPeriod(d.orientation - t.state(2), options_.orientation_period);
  const double r = std::pow(orientationSigma(d), 2), s = t.covariance(2, 2) + r;
  if (innovation * innovation > 6.63 * s) return;
  const Vector6 gain = t.covariance.col(2) / s;
  t.state += gain * innovation;
  Matrix6 i_kh = Matrix6::Identity();
  i_kh.col(2) -= gain;
  t.covariance = i_kh * t.covariance * i_kh.transpose() + r * gain * gain.transpose();
  t.state(2) = wrapAngle(t.state(2));
}

// The detection's outline moved from its own frame into the corrected track's.
Polygon ObstacleTracker::inTrackFrame(const ObstacleTrack& t, const ObstacleDetection& d) {
  const Pose2 track{t.state(0), t.state(1), t.state(2)}, seen{d.position.x(), d.position.y(), d.orientation};
  return transformed(d.outline, track.relative(seen));
}

namespace {

// An outline placed at `pose`, or the box of the half sides where it has none.
Polygon placedOutline(const Polygon& outline, double half_length, double half_width, const Pose2& pose) {
  return transformed(outline.size() >= 3 ? outline : rectangle(std::max(half_length, 1e-3), std::max(half_width, 1e-3)), pose);
}

}  // namespace

Polygon ObstacleTracker::footprint(const ObstacleDetection& d) {
  return placedOutline(d.outline, d.half_length, d.half_width, {d.position.x(), d.position.y(), d.orientation});
}

Polygon ObstacleTrack::footprint() const { return placedOutline(outline, half_length, half_width, {state(0), state(1), state(2)}); }

bool ObstacleTracker::translates(const ObstacleTrack& t) const {
  const Eigen::Vector2d v = t.state.segment<2>(3);
  return v.dot(t.covariance.block<2, 2>(3, 3).ldlt().solve(v)) > options_.still_gate;
}

bool ObstacleTracker::turns(const ObstacleTrack& t) const {
  return t.state(5) * t.state(5) > options_.still_turn_gate * t.covariance(5, 5);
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
  std::vector<ObstacleTrack> last_seen;  // for tracks that turn out hidden
  for (ObstacleTrack& t : tracks_) last_seen.push_back(t), predict(t, time);
  std::vector<bool> partial(detections.size(), false);
  for (std::size_t di = 0; di < detections.size(); ++di) partial[di] = hidden && intersects(*hidden, footprint(detections[di]));

  // Global nearest neighbour over the whole detections: all gated pairs, cheapest first.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t ti = 0; ti < tracks_.size(); ++ti) {
    for (std::size_t di = 0; di < detections.size(); ++di) {
      if (partial[di]) continue;
      const Eigen::Vector3d v = innovation(tracks_[ti], detections[di]);
      const double distance = v.dot(innovationCovariance(tracks_[ti], detections[di]).ldlt().solve(v));
      if (distance <= options_.gate) pairs.emplace_back(distance, ti, di);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> track_taken(tracks_.size(), false), detection_taken(detections.size(), false);
  for (const auto& [distance, ti, di] : pairs) {
    if (track_taken[ti] || detection_taken[di]) continue;
    track_taken[ti] = detection_taken[di] = true;
    ObstacleTrack& t = tracks_[ti];
    if (t.whole) {
      correct(t, detections[di]);
    } else {
      const ObstacleTrack restarted = born(time, detections[di], t.id);
      t.state = restarted.state, t.covariance = restarted.covariance, t.outline = restarted.outline;
      t.half_length = restarted.half_length, t.half_width = restarted.half_width, t.whole = true;
    }
    ++t.hits, t.misses = 0;
    t.confirmed = t.confirmed || t.hits >= options_.confirm_hits;
  }
  // Cut-off detections keep the tracks under them alive.
  for (std::size_t di = 0; di < detections.size(); ++di) {
    if (!partial[di]) continue;
    const Polygon seen = footprint(detections[di]);
    for (std::size_t ti = 0; ti < tracks_.size(); ++ti) {
      ObstacleTrack& t = tracks_[ti];
      if (!intersects(seen, t.footprint())) continue;
      detection_taken[di] = true;
      if (track_taken[ti]) continue;
      track_taken[ti] = true;
      ++t.hits, t.misses = 0;
      t.confirmed = t.confirmed || t.hits >= options_.confirm_hits;
      keepStill(t, last_seen[ti]);
      correctOrientation(t, detections[di]);
      if (standsStill(t) && t.outline.size() >= 3) {
        Polygon both = t.outline;
        const Polygon more = inTrackFrame(t, detections[di]);
        both.insert(both.end(), more.begin(), more.end());
        t.outline = convexHull(std::move(both));
      }
    }
  }
  for (std::size_t ti = 0; ti < tracks_.size(); ++ti) {
    if (track_taken[ti]) continue;
    ObstacleTrack& t = tracks_[ti];
    const ObstacleTrack& seen = last_seen[ti];
    if (!hidden || !intersects(*hidden, seen.footprint())) {
      ++t.misses;
    } else {
      keepStill(t, seen);
    }
  }
  std::erase_if(tracks_, [&](const ObstacleTrack& t) { return t.misses >= options_.drop_misses; });

  for (std::size_t di = 0; di < detections.size(); ++di) {
    if (detection_taken[di]) continue;
    ObstacleTrack t = born(time, detections[di], next_id_++);
    t.whole = !partial[di];
    tracks_.push_back(t);
  }
}

// A standing obstacle that the robot's body hides, in part or whole, stays where it
// was last seen, as sure as it was then: neither the noise in its velocity nor a
// gate that grows while it is hidden should move it, or let it take a detection of
// another obstacle far off (it took a marker dropped 90 cm away).
void ObstacleTracker::hold(ObstacleTrack& t, const ObstacleTrack& last_seen) {
  t.state.head<3>() = last_seen.state.head<3>();
  t.covariance = last_seen.covariance;
}

// A hidden track moves only as the map moves it (see still_gate). A spinning blade's
// centre velocity is noise about zero - its pixel extent jumps by a centimetre at
// some angles, which the filter reads as 2 cm/s for a few frames - and predicted
// with it through 2 s under the body, the blade drifted 6 cm from where the camera
// saw it come out, far enough for its cut-off blob to start a second, standing track.
void ObstacleTracker::keepStill(ObstacleTrack& t, const ObstacleTrack& last_seen) const {
  if (standsStill(last_seen)) return hold(t, last_seen);
  if (!translates(last_seen)) t.state.head<2>() = last_seen.state.head<2>();
  if (!turns(last_seen)) t.state(2) = last_seen.state(2);
}

// A new track: the pose as seen, the velocity unknown.
ObstacleTrack ObstacleTracker::born(double time, const ObstacleDetection& d, int id) const {
  ObstacleTrack t;
  t.id = id;
  t.time = time;
  t.state << d.position.x(), d.position.y(), wrapAngle(d.orientation), 0, 0, 0;
  t.covariance.setZero();
  t.covariance.diagonal() << std::pow(options_.position_sigma, 2), std::pow(options_.position_sigma, 2),
      std::pow(oriented(d) ? std::min(orientationSigma(d), kHalfPi) : kHalfPi, 2), std::pow(options_.initial_speed_sigma, 2),
      std::pow(options_.initial_speed_sigma, 2), std::pow(options_.initial_yaw_rate_sigma, 2);
  t.half_length = d.half_length, t.half_width = d.half_width;
  t.outline = inTrackFrame(t, d);
  t.hits = 1;
  t.confirmed = options_.confirm_hits <= 1;
  return t;
}

std::vector<Obstacle> ObstacleTracker::obstacles(double margin) const {
  if (!(margin >= 0) || !std::isfinite(margin)) throw InputError("obstacle tracker", "margin", "must be finite and not negative");
  std::vector<Obstacle> out;
  for (const ObstacleTrack& t : tracks_) {
    if (!t.confirmed) continue;
    const Vector6& x = t.state;
    // Back to time 0 along the estimated motion: poseAt(t.time) is the estimate.
    const Eigen::Vector2d velocity = translates(t) ? Eigen::Vector2d(x(3), x(4)) : Eigen::Vector2d::Zero();
    const double yaw_rate = turns(t) ? x(5) : 0.0;
    const Pose2 at_zero{x(0) - velocity.x() * t.time, x(1) - velocity.y() * t.time, wrapAngle(x(2) - yaw_rate * t.time)};
    const std::string name = "track " + std::to_string(t.id);
    const double m = margin;
    Obstacle o = t.outline.size() >= 3 ? Obstacle::polygon(name, grown(t.outline, m), options_.top, at_zero)
                                       : Obstacle::box(name, std::max(t.half_length, 1e-3) + m, std::max(t.half_width, 1e-3) + m,
                                                       options_.top, at_zero);
    o.velocity = velocity, o.angular_velocity = yaw_rate;
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace sensable::maps
