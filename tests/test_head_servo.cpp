// The head's gaze servo (thesis §8.3): exponential convergence, velocity and
// acceleration limits, joint limits, and aims relative to the current gaze.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/core/error.h"
#include "robots/head_servo.h"

using namespace sensable;
using namespace sensable::robots;

TEST_CASE("head servo: the error decays as exp(-gain t) while no limit binds", "[robots][head]") {
  HeadServoOptions o;
  o.max_velocity = o.max_acceleration = 1e6;  // no limit binds
  HeadServo servo(o);
  servo.aimAt({0.1, -0.05});
  for (int k = 0; k < 20; ++k) servo.step();  // 0.2 s
  const double decay = std::exp(-o.gain * 0.2);
  CHECK(0.1 - servo.angles().yaw == Approx(0.1 * decay).epsilon(1e-9));
  CHECK(-0.05 - servo.angles().pitch == Approx(-0.05 * decay).epsilon(1e-9));
}

TEST_CASE("head servo: velocity and acceleration stay within their limits, and it settles on the aim", "[robots][head]") {
  HeadServoOptions o;  // 1.5 rad/s, 10 rad/s^2, 100 Hz
  HeadServo servo(o);
  servo.aimAt({0.7, -0.4});  // 40 and 23 degrees: far enough for both limits to bind
  double previous_yaw_velocity = 0, previous_pitch_velocity = 0, fastest = 0;
  for (int k = 0; k < 300; ++k) {
    servo.step();
    const visibility::HeadAngles& v = servo.velocity();
    CHECK(std::abs(v.yaw) <= o.max_velocity + 1e-12);
    CHECK(std::abs(v.pitch) <= o.max_velocity + 1e-12);
    CHECK(std::abs(v.yaw - previous_yaw_velocity) <= o.max_acceleration * o.period + 1e-12);
    CHECK(std::abs(v.pitch - previous_pitch_velocity) <= o.max_acceleration * o.period + 1e-12);
    previous_yaw_velocity = v.yaw, previous_pitch_velocity = v.pitch;
    fastest = std::max(fastest, std::abs(v.yaw));
  }
  CHECK(fastest == Approx(o.max_velocity));  // the velocity limit did bind
  CHECK(servo.angles().yaw == Approx(0.7).margin(1e-6));
  CHECK(servo.angles().pitch == Approx(-0.4).margin(1e-6));
}

TEST_CASE("head servo: aims are clamped to the joint limits and may be given relative to the gaze", "[robots][head]") {
  HeadServoOptions o;
  o.limits.coupled_pitch = true;
  HeadServo servo(o, {0.2, 0});
  servo.aimAt({2.0, -1.0});  // beyond 45 degrees of yaw; at that yaw the coupled rule allows 45 - 0.5952 * 45 = 18.2 degrees
  CHECK(servo.target().yaw == Approx(45 * M_PI / 180));
  CHECK(servo.target().pitch == Approx(-(45 - 0.5952 * 45) * M_PI / 180));
  for (int k = 0; k < 400; ++k) servo.step();
  CHECK(servo.angles().yaw == Approx(45 * M_PI / 180).margin(1e-6));
  servo.aimBy({-0.1, 0.05});  // the target seen 0.1 rad right of and 0.05 rad above the image centre
  CHECK(servo.target().yaw == Approx(45 * M_PI / 180 - 0.1));
  CHECK_THROWS_WITH(servo.aimAt({NAN, 0}), Catch::Contains("target: angles must be finite"));
  o.gain = 0;
  CHECK_THROWS_WITH(HeadServo(o), Catch::Contains("gain: must be positive"));
}

TEST_CASE("head servo: HRP-2's robot file gives its limits", "[robots][head]") {
  const RobotModel hrp2 = loadRobot(robotFile("hrp2"));
  HeadServo servo(servoOptions(hrp2.headModel("the head servo")));
  servo.aimAt({0, -1.0});  // straight ahead the robot may look 45 degrees down
  CHECK(servo.target().pitch == Approx(-45 * M_PI / 180));
  double fastest = 0;
  for (int k = 0; k < 100; ++k) fastest = std::max(fastest, (servo.step(), std::abs(servo.velocity().pitch)));
  CHECK(fastest == Approx(hrp2.head->max_velocity));  // a 45 degree turn reaches the file's speed limit
}
