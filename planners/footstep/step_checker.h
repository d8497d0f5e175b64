#pragma once
// Whether one step is executable on a time-parameterised map, and what it takes:
// the landing sole on free, flat-enough ground; step-up and step-down within the
// robot's limits; the swing leg's swept region clear up to the leg clearance; and,
// against moving obstacles, the landing foot, the stance foot and the swept region
// clear at times sampled through the swing and the next stance.
#include <cstdint>
#include <limits>
#include <vector>

#include "engine/core/flat_hash_map.h"
#include "engine/maps/timed_map.h"
#include "planners/footstep/footstep_types.h"
#include "robots/robot_model.h"

namespace sensable::planners {

// Margins of the checks, metres.
inline constexpr double kSweepMargin = 0.02;  // the swept region grows by this (the sole turns while it swings)
// Regions checked against moving obstacles grow by this; the obstacles are sampled in
// time so that no point of them moves more than twice it between samples, so an
// overlap between samples still shows as one with the grown region at a sample.
inline constexpr double kMovingMargin = 0.04;
inline constexpr double kSwingMargin = 0.03;  // the swing apex stays this far above what it clears
inline constexpr double kHavenHorizon = 5.0;  // seconds a haven must stay clear of obstacles moving in a line

struct StepVerdict {
  bool ok = false;
  const char* reason = "";  // why not, for messages and statistics
  double z = 0;             // ground height under the landing sole
  double duration = 0;      // slowed for long steps and for stepping up or down
  double apex = 0;          // the swing's clearance height
  bool steps_over = false;
};

// What StepChecker::step holds moving obstacles to account for; the defaults are a plan's.
struct MovingChecks {
  // The stance foot through the swing. Not at a trusted start: no step can move it,
  // and standing keeps it there too.
  bool stance = true;
  double landing_hold = -1;  // the landing sole this long after it lands; negative: a step cycle
};

// How a checker hedges what its map may have wrong.
struct CheckMargins {
  // A moving obstacle must also be clear of what is checked this many seconds before
  // and after the interval it is needed for (robustness to errors in a perceived
  // obstacle's phase, which grow with its speed, not its size).
  double time = 0;
  // And by this distance, which grows with how far past `from` it is predicted:
  // `spread_rate` metres a second, up to `spread_max` (an estimated blade's tip
  // drifts with the error in its turn rate, from one estimate to the next).
  double spread_rate = 0, spread_max = 0, from = 0;
  double spreadAt(double t) const { return std::min(spread_max, spread_rate * std::max(0.0, t - from)); }
  // The ground under a sole is judged over the sole grown by this, metres: a map from
  // perception puts a step's edge only to within a cell or two, and a sole planned to
  // overhang a tread by that much would otherwise pass as standing on it.
  double ground = 0;
};

class StepChecker {
 public:
  // ground() verdicts by exact sole pose: searches test the same lattice footholds
  // over and over (on maps with moving obstacles, once per arrival time).
  struct PoseKey {
    double x, y, yaw;
    bool operator==(const PoseKey&) const = default;
  };
  struct PoseHash {
    std::uint64_t operator()(const PoseKey& k) const;
  };
  using GroundCache = FlatHashMap<PoseKey, StepVerdict, PoseHash>;

  // `cache`, if given, is cleared and used instead of the checker's own, so that a
  // planner can keep one table across searches.
  StepChecker(const robots::RobotModel& robot, const maps::TimedMap& map, GroundCache* cache = nullptr, CheckMargins margins = {});
  StepChecker(const StepChecker&) = delete;  // points at its own cache
  StepChecker& operator=(const StepChecker&) = delete;

  // Where the sole would stand (no swing) from `time` for `hold` seconds: starts.
  StepVerdict foothold(const maps::Pose2& pose, double time, double hold) const;
  // The swing foot leaves `from` while standing on `stance` at `start_time` and lands at `landing`.
  StepVerdict step(const Foothold& stance, const Foothold& from, const maps::Pose2& landing, double start_time,
                   MovingChecks moving = {}) const;
  // How long a sole put down at `pose` at `time` stays clear of moving obstacles, in
  // seconds, up to `horizon`.
  double clearance(const maps::Pose2& pose, double time, double horizon) const;

  // Whether the robot may stand on these two soles from `time` on: no moving obstacle
  // comes within reach of them (and the spread's most) for kHavenHorizon (a spinning
  // blade: ever).
  bool haven(const maps::Pose2& a, const maps::Pose2& b, double time) const;
  // Whether the robot stands in havens at the start and after every step of a plan
  // from it: a plan that takes no window through the moving obstacles.
  bool keepsToHavens(const Stance& start, const std::vector<PlannedStep>& steps) const;

  // The swing's swept region: both soles' hull, grown by `margin` (by default for the
  // turn of the sole; 0 gives the hull itself).
  maps::Polygon sweptRegion(const maps::Pose2& from, const maps::Pose2& landing, double margin = kSweepMargin) const;

  const robots::RobotModel& robot() const { return robot_; }
  const maps::TimedMap& map() const { return map_; }

 private:
  // A moving obstacle, for a quick test of whether it can come near a region at all.
  struct Mover {
    const maps::Obstacle* obstacle;
    double radius;  // of the circle round its origin that holds every piece
    double top;     // of its highest piece
  };
  // The sole on the static ground: free, on the map, flat enough; sets z.
  StepVerdict ground(const maps::Pose2& pose) const;
  StepVerdict groundUncached(const maps::Pose2& pose) const;
  // No moving obstacle whose top exceeds `above` overlaps `guarded` (a region grown
  // by kMovingMargin) at any time in [t0, t1], widened by the margins.
  bool movingClear(const maps::Polygon& guarded, double t0, double t1, double above) const;
  // The same over [t0, t1], as when it stops being known clear: `clear`, the last
  // sample before the first that meets the region (t1 if none does), and `met`, that
  // first sample (infinite if none). Clear over [t0, t] for t <= clear; not for t >= met.
  struct Clearance {
    double clear, met;
  };
  Clearance movingClearUntil(const maps::Polygon& guarded, double t0, double t1, double above) const;
  // The stance foot at `pose` clear of moving obstacles from `start` until `until`:
  // the same for every step from one stance but for how long the step takes, so the
  // last stance's clearance is kept.
  bool stanceClear(const maps::Pose2& pose, double start, double until) const;

  const robots::RobotModel& robot_;
  const maps::TimedMap& map_;
  maps::Polygon sole_, guarded_sole_, ground_sole_;  // the sole; grown by kMovingMargin; by the ground margin
  std::vector<Mover> movers_;
  double tallest_mover_ = -std::numeric_limits<double>::infinity();
  mutable maps::Polygon scratch_;  // a placed piece; the checker belongs to one search
  struct StanceMemo {
    bool valid = false;
    maps::Pose2 pose;
    double start = 0, end = 0;
    Clearance clearance{0, 0};
  };
  mutable StanceMemo stance_memo_;
  GroundCache own_cache_{16};
  GroundCache* ground_cache_;
  CheckMargins margins_;
};

}  // namespace sensable::planners
