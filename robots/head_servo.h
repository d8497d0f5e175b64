#pragma once
// The head's gaze control of thesis §8.3: an exponential law drives yaw and pitch to
// the angles that centre the target, within velocity and acceleration limits and the
// head's joint limits (view_measures.h). It steps at the control rate (100 Hz on
// HRP-2); the target is refreshed at the tracker's rate (30 Hz) as angles relative to
// where the head points now (eqs. 8.5-8.6 from the tracked pose in the camera frame).
#include "engine/visibility/view_measures.h"
#include "robots/robot_model.h"

namespace sensable::robots {

struct HeadServoOptions {
  double gain = 6.0;               // 1/s: the error falls as exp(-gain t) while no limit binds
  double max_velocity = 1.5;       // rad/s, each joint
  double max_acceleration = 10.0;  // rad/s^2, each joint
  double period = 0.01;            // s, the control step
  visibility::HeadLimits limits;
};

// The servo of a robot file's head: its joint and speed limits, the default gain and rate.
HeadServoOptions servoOptions(const HeadModel& head);

class HeadServo {
 public:
  // Throws InputError for a gain, limit or period that is not positive and finite.
  explicit HeadServo(const HeadServoOptions& options = {}, const visibility::HeadAngles& start = {});

  // A new aim, relative to where the head points now; clamped to the joint limits.
  void aimBy(const visibility::HeadAngles& offset);
  // A new aim in head angles; clamped to the joint limits.
  void aimAt(const visibility::HeadAngles& target);
  // One control period: returns the new head angles.
  const visibility::HeadAngles& step();

  const visibility::HeadAngles& angles() const { return angles_; }
  const visibility::HeadAngles& velocity() const { return velocity_; }
  const visibility::HeadAngles& target() const { return target_; }

 private:
  HeadServoOptions options_;
  visibility::HeadAngles angles_, velocity_, target_;
};

}  // namespace sensable::robots
