#pragma once
// Whether one step is executable on a time-parameterised map, and what it takes:
// the landing sole on free, flat-enough ground; step-up and step-down within the
// robot's limits; the swing leg's swept region clear up to the leg clearance; and,
// against moving obstacles, the landing foot, the stance foot and the swept region
// clear at times sampled through the swing and the next stance.
#include <vector>

#include "engine/maps/timed_map.h"
#include "planners/footstep/footstep_types.h"
#include "robots/robot_model.h"

namespace sensable::planners {

struct StepVerdict {
  bool ok = false;
  const char* reason = "";  // why not, for messages and statistics
  double z = 0;             // ground height under the landing sole
  double duration = 0;      // slowed for long steps and for stepping up or down
  double apex = 0;          // the swing's clearance height
  bool steps_over = false;
};

class StepChecker {
 public:
  StepChecker(const robots::RobotModel& robot, const maps::TimedMap& map);

  // Where the sole would stand (no swing) from `time` for one step: starts and goals.
  StepVerdict foothold(const maps::Pose2& pose, double time) const;
  // The swing foot leaves `from` while standing on `stance` at `start_time` and lands at `landing`.
  StepVerdict step(const Foothold& stance, const Foothold& from, const maps::Pose2& landing, double start_time) const;

  const robots::RobotModel& robot() const { return robot_; }
  const maps::TimedMap& map() const { return map_; }

 private:
  // A moving obstacle, for a quick test of whether it can come near a region at all.
  struct Mover {
    const maps::Obstacle* obstacle;
    double radius;  // of the circle round its origin that holds every piece
    double speed;   // of its fastest point
  };
  // The sole on the static ground: free, on the map, flat enough; sets z.
  StepVerdict ground(const maps::Pose2& pose) const;
  // No moving obstacle whose top exceeds `above` overlaps `region` at any time in
  // [t0, t1] (times sampled so that no point moves more than the margin between two).
  bool movingClear(const maps::Polygon& region, double t0, double t1, double above) const;

  const robots::RobotModel& robot_;
  const maps::TimedMap& map_;
  maps::Polygon sole_;
  std::vector<Mover> movers_;
  mutable maps::Polygon scratch_;  // a placed piece; the checker belongs to one search
};

// Margins of the checks, metres.
inline constexpr double kSweepMargin = 0.02;  // the swept region grows by this (the sole turns while it swings)
inline constexpr double kTimeMargin = 0.02;   // moving obstacles travel at most this between time samples
inline constexpr double kSwingMargin = 0.03;  // the swing apex stays this far above what it clears

}  // namespace sensable::planners
