#pragma once
// A walking robot as the footstep planner sees it (thesis ch. 4-6): feet, the
// footholds reachable in one step, step-up/down and swing-clearance limits, step
// timing and the camera height. Read from the YAML files in robots/.
#include <optional>
#include <string>
#include <vector>

#include "engine/maps/planar.h"
#include "engine/visibility/view_measures.h"

namespace sensable::robots {

enum class Foot { Left, Right };
inline Foot other(Foot f) { return f == Foot::Left ? Foot::Right : Foot::Left; }
inline const char* name(Foot f) { return f == Foot::Left ? "left" : "right"; }

struct StepAction {
  // Where the swing foot lands relative to the stance foot, written for a left swing
  // from a right stance (y to the left); a right swing mirrors y and yaw.
  double x = 0, y = 0, yaw = 0;
  maps::Pose2 forSwing(Foot swing) const {
    return swing == Foot::Left ? maps::Pose2{x, y, yaw} : maps::Pose2{x, -y, -yaw};
  }
};

// A pan-tilt head (thesis §8.2-8.3): the joint limits the visibility cost and the
// head servo respect, and how fast the servo may drive the joints.
struct HeadModel {
  visibility::HeadLimits limits;
  double max_velocity = 1.5;       // rad/s, each joint
  double max_acceleration = 10.0;  // rad/s^2, each joint
};

struct RobotModel {
  std::string name, source;  // source: where the dimensions come from
  std::string file;          // the file it was read from (empty: built in code)
  double foot_length = 0.22, foot_width = 0.13;  // the sole's rectangle, centred on the foot frame
  double stance_width = 0.19;                    // lateral distance of the feet standing still
  double max_step_up = 0.15, max_step_down = 0.15;
  double leg_clearance = 0.10;         // highest obstacle the swing foot clears, above the higher foothold
  double max_height_variance = 1e-4;   // m^2 under one sole: how flat a foothold must be,
  double max_height_range = 0.02;      // and the most its highest and lowest cells may differ (m)
  double step_duration = 0.8;          // nominal step cycle, s
  double nominal_step_length = 0.25;   // steps longer than this are slowed down
  double slow_per_metre = 1.0;         // extra s per metre beyond the nominal length
  double slow_per_metre_height = 2.0;  // extra s per metre of step up or down
  std::optional<double> camera_height;  // the head camera above the feet's ground, metres
  std::optional<HeadModel> head;
  std::vector<StepAction> actions;

  // The camera height, or InputError naming the file, the field and `purpose` (what
  // needs it) when the robot file gives none.
  double cameraHeight(const std::string& purpose) const;
  // The head, or InputError naming the file and `purpose` when it has none.
  const HeadModel& headModel(const std::string& purpose) const;

  maps::Polygon sole() const { return maps::rectangle(foot_length / 2, foot_width / 2); }
  // The longest foothold displacement of any action: bounds the progress of one step.
  double maxReach() const;
  // Refuses non-finite or non-positive sizes, an empty action set and actions that
  // put the feet on top of each other; `source` names the file in the message.
  void validate(const std::string& source) const;
};

// Reads a robot file (see robots/asimo.yaml).
RobotModel loadRobot(const std::string& path);
// robots/<name>.yaml from the installed data directory ("asimo", "hrp2").
std::string robotFile(const std::string& name);

}  // namespace sensable::robots
