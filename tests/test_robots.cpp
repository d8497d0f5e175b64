// Robot files: the shipped robots load, malformed files are refused with file and field.
#include <catch2/catch.hpp>

#include <numbers>

#include "engine/core/error.h"
#include "robots/robot_model.h"
#include "support/files.h"

using namespace sensable;
using namespace sensable::robots;

namespace {

std::string writeRobot(const std::string& name, const std::string& text) { return test::writeFile(name, text); }

const char* kMinimal = "name: tiny\nfoot: {length: 0.2, width: 0.1}\nactions:\n  - [0.1, 0.2, 10]\n";

}  // namespace

TEST_CASE("the shipped robots load with their published figures", "[robots]") {
  const RobotModel asimo = loadRobot(robotFile("asimo"));
  CHECK(asimo.name == "ASIMO");
  CHECK(asimo.step_duration == Approx(0.8));
  CHECK(asimo.actions.size() >= 12);
  CHECK_FALSE(asimo.source.empty());
  const RobotModel hrp2 = loadRobot(robotFile("hrp2"));
  CHECK(hrp2.camera_height == Approx(1.4));
  REQUIRE(hrp2.head);
  CHECK(hrp2.head->limits.yaw_max == Approx(std::numbers::pi / 4));
  CHECK(hrp2.head->limits.pitchLimit(0) == Approx(std::numbers::pi / 4));
  CHECK(hrp2.head->limits.pitchLimit(std::numbers::pi / 4) == Approx((45 - 0.5952 * 45) * std::numbers::pi / 180));
  CHECK_FALSE(asimo.head);
  CHECK(hrp2.step_duration == Approx(0.7));
  CHECK(hrp2.max_step_up >= 0.15);  // climbs the 0.15 m stairs of the scenes
  CHECK(hrp2.maxReach() == Approx(std::hypot(0.3, 0.19)));
}

TEST_CASE("a right swing mirrors the action", "[robots]") {
  const StepAction a{0.1, 0.2, 0.3};
  const maps::Pose2 l = a.forSwing(Foot::Left), r = a.forSwing(Foot::Right);
  CHECK(l.y == Approx(0.2));
  CHECK(r.y == Approx(-0.2));
  CHECK(r.yaw == Approx(-0.3));
}

TEST_CASE("malformed robot files name the file and field", "[robots]") {
  const RobotModel tiny = loadRobot(writeRobot("tiny.yaml", kMinimal));
  CHECK(tiny.actions[0].yaw == Approx(10 * std::numbers::pi / 180));
  CHECK_THROWS_WITH(loadRobot(test::tempDir() + "/absent.yaml"), Catch::Contains("absent.yaml: robot file: does not exist"));
  CHECK_THROWS_WITH(loadRobot(writeRobot("unknown.yaml", std::string(kMinimal) + "wings: 2\n")),
                    Catch::Contains("unknown.yaml: wings: is not a robot setting"));
  CHECK_THROWS_WITH(loadRobot(writeRobot("type.yaml", "name: t\nfoot: {length: long}\nactions: [[0.1, 0.2, 0]]\n")),
                    Catch::Contains("type.yaml: foot.length: has the wrong type"));
  CHECK_THROWS_WITH(loadRobot(writeRobot("empty.yaml", "name: t\nactions: []\n")),
                    Catch::Contains("empty.yaml: actions: is empty"));
  CHECK_THROWS_WITH(loadRobot(writeRobot("cross.yaml", "name: t\nactions: [[0.1, 0.05, 0]]\n")),
                    Catch::Contains("cross.yaml: actions[0]: y must be at least the foot width"));
  CHECK_THROWS_WITH(loadRobot(writeRobot("short.yaml", "name: t\nactions: [[0.1, 0.2]]\n")),
                    Catch::Contains("actions[0]: must be [x, y, yaw_degrees]"));
  CHECK_THROWS_WITH(loadRobot(writeRobot("neg.yaml", std::string(kMinimal) + "timing: {step_duration: -1}\n")),
                    Catch::Contains("neg.yaml: timing.step_duration: must be positive"));
  CHECK_THROWS_AS(loadRobot(writeRobot("syntax.yaml", "name: [unclosed\n")), ParseError);
  CHECK_THROWS_WITH(loadRobot(writeRobot("head.yaml", std::string(kMinimal) + "head: {yaw_limit: 0}\n")),
                    Catch::Contains("head.yaml: head.yaw_limit: must be positive"));
  CHECK_THROWS_WITH(loadRobot(writeRobot("slope.yaml", std::string(kMinimal) + "head: {coupled_pitch: {intercept: 45, slope: -1}}\n")),
                    Catch::Contains("slope.yaml: head.coupled_pitch.slope: must be finite and not negative"));
  // What a robot file leaves out is refused where it is needed, naming the file.
  CHECK_FALSE(tiny.camera_height);
  CHECK_THROWS_WITH(tiny.cameraHeight("visibility planning"),
                    Catch::Contains("tiny.yaml: camera_height: is missing; visibility planning needs it"));
  CHECK_THROWS_WITH(tiny.headModel("the head servo"), Catch::Contains("tiny.yaml: head: is missing"));
}
