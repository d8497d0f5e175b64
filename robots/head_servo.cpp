#include "robots/head_servo.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"

namespace sensable::robots {
namespace {

bool positiveFinite(double v) { return v > 0 && std::isfinite(v); }

// One joint: the exponential law's velocity for this period (the exact decay over it,
// not Euler's), then the acceleration and velocity limits.
double jointStep(double angle, double target, double& velocity, const HeadServoOptions& o) {
  const double wanted = (target - angle) * (1 - std::exp(-o.gain * o.period)) / o.period;
  const double reachable = std::clamp(wanted, velocity - o.max_acceleration * o.period, velocity + o.max_acceleration * o.period);
  velocity = std::clamp(reachable, -o.max_velocity, o.max_velocity);
  return angle + velocity * o.period;
}

}  // namespace

HeadServoOptions servoOptions(const HeadModel& head) {
  HeadServoOptions o;
  o.limits = head.limits;
  o.max_velocity = head.max_velocity;
  o.max_acceleration = head.max_acceleration;
  return o;
}

HeadServo::HeadServo(const HeadServoOptions& options, const visibility::HeadAngles& start) : options_(options) {
  if (!positiveFinite(options.gain)) throw InputError("head servo", "gain", "must be positive and finite");
  if (!positiveFinite(options.max_velocity)) throw InputError("head servo", "max_velocity", "must be positive and finite");
  if (!positiveFinite(options.max_acceleration)) throw InputError("head servo", "max_acceleration", "must be positive and finite");
  if (!positiveFinite(options.period)) throw InputError("head servo", "period", "must be positive and finite");
  if (!std::isfinite(start.yaw) || !std::isfinite(start.pitch)) throw InputError("head servo", "start", "angles must be finite");
  aimAt(start);
  angles_ = target_;
}

void HeadServo::aimAt(const visibility::HeadAngles& target) {
  if (!std::isfinite(target.yaw) || !std::isfinite(target.pitch)) throw InputError("head servo", "target", "angles must be finite");
  const visibility::HeadLimits& l = options_.limits;
  target_.yaw = std::clamp(target.yaw, -l.yaw_max, l.yaw_max);
  const double pitch_max = l.pitchLimit(target_.yaw);
  target_.pitch = std::clamp(target.pitch, -pitch_max, pitch_max);
}

void HeadServo::aimBy(const visibility::HeadAngles& offset) { aimAt({angles_.yaw + offset.yaw, angles_.pitch + offset.pitch}); }

const visibility::HeadAngles& HeadServo::step() {
  angles_.yaw = jointStep(angles_.yaw, target_.yaw, velocity_.yaw, options_);
  angles_.pitch = jointStep(angles_.pitch, target_.pitch, velocity_.pitch, options_);
  return angles_;
}

}  // namespace sensable::robots
