#include "planners/footstep/step_checker.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "engine/core/error.h"

namespace sensable::planners {
namespace {

// The closest a point moving from a at velocity v comes to p during [0, duration].
double closestApproach(const Eigen::Vector2d& a, const Eigen::Vector2d& v, double duration, const Eigen::Vector2d& p) {
  const double vv = v.squaredNorm();
  const double t = vv > 0 ? std::clamp((p - a).dot(v) / vv, 0.0, duration) : 0.0;
  return (a + v * t - p).norm();
}

// The distance from a point to a convex polygon (0 inside).
double distanceTo(const maps::Polygon& polygon, const Eigen::Vector2d& p) {
  if (maps::contains(polygon, p)) return 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d ab = polygon[(i + 1) % polygon.size()] - a;
    const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-18), 0.0, 1.0);
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

}  // namespace

std::uint64_t StepChecker::PoseHash::operator()(const PoseKey& k) const {
  return mixBits(std::bit_cast<std::uint64_t>(k.x)) ^ mixBits(std::bit_cast<std::uint64_t>(k.y) + 1) * 3 ^
         std::bit_cast<std::uint64_t>(k.yaw);
}

StepChecker::StepChecker(const robots::RobotModel& robot, const maps::TimedMap& map, GroundCache* cache, CheckMargins margins)
    : robot_(robot),
      map_(map),
      sole_(robot.sole()),
      guarded_sole_(maps::grown(sole_, kMovingMargin)),
      ground_sole_(margins.ground > 0 ? maps::grown(sole_, margins.ground) : sole_),
      ground_cache_(cache ? cache : &own_cache_),
      margins_(margins) {
  for (const auto& [value, name] : {std::pair{margins.time, "time_margin"}, std::pair{margins.spread_rate, "spread_rate"},
                                    std::pair{margins.spread_max, "spread_max"}, std::pair{margins.ground, "ground_margin"}})
    if (!(value >= 0) || !std::isfinite(value)) throw InputError("step checker", name, "must be finite and not negative");
  if (!std::isfinite(margins.from)) throw InputError("step checker", "from", "must be finite");
  ground_cache_->clear();
  for (int index : map.movingObstacles()) {
    const maps::Obstacle& o = map.obstacles()[std::size_t(index)];
    double radius = 0, top = -std::numeric_limits<double>::infinity();
    for (const auto& piece : o.pieces) {
      top = std::max(top, piece.top);
      for (const auto& v : piece.outline) radius = std::max(radius, v.norm());
    }
    movers_.push_back({&o, radius, top});
    tallest_mover_ = std::max(tallest_mover_, top);
  }
}

bool StepChecker::movingClear(const maps::Polygon& guarded, double t0, double t1, double above) const {
  return movingClearUntil(guarded, t0, t1, above).clear >= t1;
}

StepChecker::Clearance StepChecker::movingClearUntil(const maps::Polygon& guarded, double t0, double t1, double above) const {
  const double time_margin = margins_.time;
  t0 -= time_margin, t1 += time_margin;  // widened; `clear` below is in these times
  const Eigen::AlignedBox2d box = maps::bounds(guarded);
  const Eigen::Vector2d centre = box.center();
  const double reach = (box.max() - centre).norm();
  // The first sample of any obstacle that meets the region, and the last before which
  // all samples of all of them were clear.
  double met = std::numeric_limits<double>::infinity(), clear = t1;
  for (const Mover& m : movers_) {
    if (m.top <= above) continue;
    const maps::Obstacle& o = *m.obstacle;
    const maps::Pose2 start = o.poseAt(t0);
    const double travel = o.velocity.norm() * (t1 - t0);
    if (closestApproach(start.position(), o.velocity, t1 - t0, centre) > reach + m.radius + margins_.spreadAt(t1)) continue;
    // Only points this near the obstacle's origin can meet the region, so only they
    // bound the speed: a foot near a blade's hub sees the hub's slow points.
    const double lever = std::min(m.radius, (start.position() - centre).norm() + travel + reach);
    // The spread grows the obstacle's outline: its edge moves out that much faster.
    const double speed = o.velocity.norm() + std::abs(o.angular_velocity) * lever + margins_.spread_rate;
    // Conservative advancement: no point of the obstacle moves faster than `speed`, so
    // one `gap` from the grown region cannot meet it for gap / speed seconds. Steps
    // are at least 2 * kMovingMargin of travel: an overlap with the region between
    // two samples is then within kMovingMargin of one of them, an overlap with the
    // grown region there.
    double previous = t0;
    for (double t = t0;;) {
      // The pose at t, as poseAt(t) without wrapping the angle: only its sine and cosine count.
      const Eigen::Vector2d origin = o.pose.position() + o.velocity * t;
      const double spread = margins_.spreadAt(t);
      double gap = (origin - centre).norm() - reach - m.radius - spread;
      if (gap <= 0) {
        gap = std::numeric_limits<double>::infinity();
        const double yaw = o.pose.yaw + o.angular_velocity * t, c = std::cos(yaw), s = std::sin(yaw);
        for (const auto& piece : o.pieces) {
          if (piece.top <= above) continue;
          scratch_.clear();
          for (const auto& v : piece.outline) scratch_.emplace_back(origin.x() + c * v.x() - s * v.y(), origin.y() + s * v.x() + c * v.y());
          gap = std::min(gap, maps::separation(scratch_, guarded) - spread);
        }
        if (gap <= 0) {
          met = std::min(met, t), clear = std::min(clear, previous);
          break;
        }
      }
      if (t >= t1 || speed == 0 || t >= met) break;
      previous = t;
      t = std::min(t1, t + std::max(gap, 2 * kMovingMargin) / speed);
    }
  }
  // Back from the widened interval: an interval [t0, t] is widened to end at t + margin.
  return {clear - time_margin, met - time_margin};
}

bool StepChecker::haven(const maps::Pose2& a, const maps::Pose2& b, double time) const {
  if (movers_.empty()) return true;
  // Grown as movingClear grows what it checks, so that a haven always passes it.
  const maps::Polygon soles[2] = {maps::transformed(guarded_sole_, a), maps::transformed(guarded_sole_, b)};
  for (const Mover& m : movers_) {
    const maps::Obstacle& o = *m.obstacle;
    const Eigen::Vector2d centre = o.poseAt(time).position();
    const double radius = m.radius + margins_.spread_max;
    for (const maps::Polygon& sole : soles) {
      // A mover that only turns sweeps its circle for ever; one that also travels,
      // its circle along the line for the horizon (the sole's own circle stands in
      // for the sole then).
      if (o.velocity.squaredNorm() == 0) {
        if (distanceTo(sole, centre) <= radius) return false;
      } else {
        const Eigen::AlignedBox2d box = maps::bounds(sole);
        const double reach = (box.max() - box.center()).norm();
        if (closestApproach(centre, o.velocity, kHavenHorizon, box.center()) <= reach + radius) return false;
      }
    }
  }
  return true;
}

bool StepChecker::keepsToHavens(const Stance& start, const std::vector<PlannedStep>& steps) const {
  Foothold left = start.left, right = start.right;
  if (!haven(left.pose, right.pose, start.time)) return false;
  for (const PlannedStep& step : steps) {
    (step.foothold.foot == Foot::Left ? left : right) = step.foothold;
    if (!haven(left.pose, right.pose, step.start_time + step.duration)) return false;
  }
  return true;
}

StepVerdict StepChecker::ground(const maps::Pose2& pose) const {
  // Open floor is settled without the cache, whose misses would cost more.
  StepVerdict v;
  if (map_.openFloor(maps::bounds(maps::transformed(ground_sole_, pose)), v.z)) return v.ok = true, v;
  // Keyed by the pose itself: lattice footholds repeat exactly.
  const PoseKey key{pose.x, pose.y, pose.yaw};
  if (const StepVerdict* cached = ground_cache_->find(key)) return *cached;
  v = groundUncached(pose);
  ground_cache_->tryEmplace(key, v);
  return v;
}

StepVerdict StepChecker::groundUncached(const maps::Pose2& pose) const {
  StepVerdict v;
  const maps::Polygon sole = maps::transformed(ground_sole_, pose);
  // Flat, free ground under the sole's bounding box settles it without the exact cells.
  const maps::TimedMap::BoxStats box = map_.boxStats(maps::bounds(sole));
  if (!box.off_map && box.occupied == 0 && box.max_height == box.min_height) return v.ok = true, v.z = box.max_height, v;
  const maps::FootprintStats s = map_.terrainFootprint(sole);
  if (s.off_map) return v.reason = "off the map", v;
  if (s.occupied > 0) return v.reason = "on an obstacle", v;
  if (s.height_variance > robot_.max_height_variance || s.max_height - s.min_height > robot_.max_height_range)
    return v.reason = "on uneven ground", v;
  v.ok = true, v.z = s.max_height;  // the sole rests on the highest cells
  return v;
}

bool StepChecker::stanceClear(const maps::Pose2& pose, double start, double until) const {
  StanceMemo& m = stance_memo_;
  const bool same = m.valid && m.pose.x == pose.x && m.pose.y == pose.y && m.pose.yaw == pose.yaw && m.start == start;
  if (!same || (std::isinf(m.clearance.met) && until > m.end)) {
    // Half a step further than asked: the other steps from this stance take about as long.
    const double end = std::max(until, start + 1.5 * robot_.step_duration);
    m = {true, pose, start, end, movingClearUntil(maps::transformed(guarded_sole_, pose), start, end, -1)};
  }
  if (until <= m.clearance.clear) return true;
  if (until >= m.clearance.met) return false;
  return movingClear(maps::transformed(guarded_sole_, pose), start, until, -1);  // between the samples: look again
}

StepVerdict StepChecker::foothold(const maps::Pose2& pose, double time, double hold) const {
  StepVerdict v = ground(pose);
  if (v.ok && !movers_.empty() && !movingClear(maps::transformed(guarded_sole_, pose), time, time + hold, -1))
    v.ok = false, v.reason = "in a moving obstacle's way";
  return v;
}

maps::Polygon StepChecker::sweptRegion(const maps::Pose2& from, const maps::Pose2& landing, double margin) const {
  std::vector<Eigen::Vector2d> corners = maps::transformed(sole_, from);
  for (const auto& c : maps::transformed(sole_, landing)) corners.push_back(c);
  return maps::grown(maps::convexHull(corners), margin);
}

double StepChecker::clearance(const maps::Pose2& pose, double time, double horizon) const {
  if (movers_.empty()) return horizon;
  const Clearance c = movingClearUntil(maps::transformed(guarded_sole_, pose), time, time + horizon, -1);
  return std::isinf(c.met) ? horizon : std::max(0.0, c.clear - time);
}

StepVerdict StepChecker::step(const Foothold& stance, const Foothold& from, const maps::Pose2& landing, double start,
                              MovingChecks moving) const {
  StepVerdict v = ground(landing);
  if (!v.ok) return v;
  const double dz = v.z - stance.z;
  if (dz > robot_.max_step_up) return v.ok = false, v.reason = "step up too high", v;
  if (-dz > robot_.max_step_down) return v.ok = false, v.reason = "step down too deep", v;
  const double length = std::hypot(landing.x - from.pose.x, landing.y - from.pose.y);
  v.duration = robot_.step_duration + robot_.slow_per_metre * std::max(0.0, length - robot_.nominal_step_length) +
               robot_.slow_per_metre_height * std::abs(v.z - from.z);
  const double arrival = start + v.duration;

  const double higher = std::max(v.z, from.z);
  // Most swings pass over plain floor: a box round both soles settles that without
  // the hull. It holds the grown hull, whose corners (turns of at most 90 degrees)
  // move out by at most margin * sqrt(2).
  Eigen::AlignedBox2d reach = maps::bounds(maps::transformed(sole_, from.pose));
  reach.extend(maps::bounds(maps::transformed(sole_, landing)));
  const Eigen::Vector2d pad = Eigen::Vector2d::Constant(kSweepMargin * std::numbers::sqrt2);
  const maps::TimedMap::BoxStats box = map_.boxStats({reach.min() - pad, reach.max() + pad});
  const bool plain = !box.off_map && box.occupied == 0 && box.max_height <= higher;  // nothing to step over
  // The swing passes over moving obstacles no taller than the leg clearance.
  const bool tall_movers = tallest_mover_ > higher + robot_.leg_clearance;
  std::optional<maps::Polygon> swept;
  if (!plain || tall_movers) swept = sweptRegion(from.pose, landing);
  const maps::FootprintStats under = plain ? maps::FootprintStats{} : map_.terrainFootprint(*swept);
  const double top = plain ? box.max_height : under.off_map ? std::numeric_limits<double>::infinity() : under.max_height;
  if (top - higher > robot_.leg_clearance) return v.ok = false, v.reason = "swing leg would hit an obstacle", v;
  if (tall_movers && !movingClear(maps::grown(*swept, kMovingMargin), start, arrival, higher + robot_.leg_clearance))
    return v.ok = false, v.reason = "swing leg would hit a moving obstacle", v;
  if (moving.stance && !movers_.empty() && !stanceClear(stance.pose, start, arrival))
    return v.ok = false, v.reason = "stance foot in a moving obstacle's way", v;
  const double hold = moving.landing_hold < 0 ? robot_.step_duration : moving.landing_hold;
  if (!movers_.empty() && !movingClear(maps::transformed(guarded_sole_, landing), arrival, arrival + hold, -1))
    return v.ok = false, v.reason = "in a moving obstacle's way", v;
  // Stepping over: the swing passes keep-out cells, or ground above both footholds.
  v.steps_over = !plain && (under.occupied > 0 || top > higher + 0.01);
  v.apex = std::max(top, higher) + kSwingMargin;
  return v;
}

}  // namespace sensable::planners
