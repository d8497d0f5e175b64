#include "robots/robot_model.h"

#include <cmath>
#include <filesystem>
#include <numbers>

#include "engine/core/error.h"
#include "engine/core/yaml_reader.h"

namespace sensable::robots {

double RobotModel::maxReach() const {
  double reach = 0;
  for (const StepAction& a : actions) reach = std::max(reach, std::hypot(a.x, a.y));
  return reach;
}

void RobotModel::validate(const std::string& src) const {
  auto positive = [&](double v, const char* field) {
    if (!(v > 0) || !std::isfinite(v)) throw InputError(src, field, "must be positive and finite");
  };
  auto notNegative = [&](double v, const char* field) {
    if (!(v >= 0) || !std::isfinite(v)) throw InputError(src, field, "must be finite and not negative");
  };
  positive(foot_length, "foot.length");
  positive(foot_width, "foot.width");
  positive(stance_width, "stance_width");
  notNegative(max_step_up, "limits.step_up");
  notNegative(max_step_down, "limits.step_down");
  notNegative(leg_clearance, "limits.leg_clearance");
  positive(max_height_variance, "limits.height_variance");
  notNegative(max_height_range, "limits.height_range");
  positive(step_duration, "timing.step_duration");
  positive(nominal_step_length, "timing.nominal_step_length");
  notNegative(slow_per_metre, "timing.slow_per_metre");
  notNegative(slow_per_metre_height, "timing.slow_per_metre_height");
  if (camera_height) positive(*camera_height, "camera_height");
  if (head) {
    const visibility::HeadLimits& l = head->limits;
    positive(l.yaw_max, "head.yaw_limit");
    positive(l.pitch_max, "head.pitch_limit");
    if (l.coupled_pitch) {
      positive(l.coupled_intercept, "head.coupled_pitch.intercept");
      notNegative(l.coupled_slope, "head.coupled_pitch.slope");
    }
    positive(head->max_velocity, "head.max_velocity");
    positive(head->max_acceleration, "head.max_acceleration");
  }
  if (actions.empty()) throw InputError(src, "actions", "is empty: the robot could not take a step");
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const StepAction& a = actions[i];
    const std::string field = "actions[" + std::to_string(i) + "]";
    if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(a.yaw)) throw InputError(src, field, "must be finite");
    // A left foot landing on or right of the right stance foot would cross the legs.
    if (a.y < foot_width) throw InputError(src, field, "y must be at least the foot width (the feet would collide)");
    if (std::abs(a.yaw) > std::numbers::pi / 2) throw InputError(src, field, "yaw beyond 90 degrees");
  }
}

double RobotModel::cameraHeight(const std::string& purpose) const {
  if (!camera_height) throw InputError(file.empty() ? name : file, "camera_height", "is missing; " + purpose + " needs it");
  return *camera_height;
}

const HeadModel& RobotModel::headModel(const std::string& purpose) const {
  if (!head) throw InputError(file.empty() ? name : file, "head", "is missing; " + purpose + " needs the head's limits");
  return *head;
}

RobotModel loadRobot(const std::string& path) {
  const YAML::Node root = loadYamlFile(path, "robot file");
  const YamlReader r(path, "robot setting");
  RobotModel m;
  m.file = path;
  auto number = [&r](double& out) {
    return YamlReader::Handler([&r, &out](const YAML::Node& n, const std::string& f) { out = r.get<double>(n, f); });
  };
  auto text = [&r](std::string& out) {
    return YamlReader::Handler([&r, &out](const YAML::Node& n, const std::string& f) { out = r.get<std::string>(n, f); });
  };
  auto group = [&r](std::map<std::string, YamlReader::Handler> handlers) {
    return YamlReader::Handler([&r, handlers](const YAML::Node& n, const std::string& f) { r.map(n, f, handlers); });
  };
  auto actions = [&](const YAML::Node& n, const std::string& f) {
    if (!n.IsSequence()) r.fail(f, "must be a list of [x, y, yaw_degrees]");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string field = f + "[" + std::to_string(i) + "]";
      if (!n[i].IsSequence() || n[i].size() != 3) r.fail(field, "must be [x, y, yaw_degrees]");
      m.actions.push_back({r.get<double>(n[i][0], field), r.get<double>(n[i][1], field),
                           r.get<double>(n[i][2], field) * std::numbers::pi / 180});
    }
  };
  // Angles are degrees in the file, as the actions' are.
  auto degrees = [&r](double& out) {
    return YamlReader::Handler([&r, &out](const YAML::Node& n, const std::string& f) { out = r.get<double>(n, f) * std::numbers::pi / 180; });
  };
  auto head = [&](const YAML::Node& n, const std::string& f) {
    HeadModel& h = m.head.emplace();
    auto coupled = [&](const YAML::Node& c, const std::string& cf) {
      h.limits.coupled_pitch = true;
      r.map(c, cf, {{"intercept", degrees(h.limits.coupled_intercept)}, {"slope", number(h.limits.coupled_slope)}});
    };
    r.map(n, f,
          {{"yaw_limit", degrees(h.limits.yaw_max)},
           {"pitch_limit", degrees(h.limits.pitch_max)},
           {"coupled_pitch", coupled},
           {"max_velocity", number(h.max_velocity)},
           {"max_acceleration", number(h.max_acceleration)}});
  };
  r.map(root, "",
        {{"name", text(m.name)},
         {"source", text(m.source)},
         {"foot", group({{"length", number(m.foot_length)}, {"width", number(m.foot_width)}})},
         {"stance_width", number(m.stance_width)},
         {"limits", group({{"step_up", number(m.max_step_up)},
                           {"step_down", number(m.max_step_down)},
                           {"leg_clearance", number(m.leg_clearance)},
                           {"height_variance", number(m.max_height_variance)},
                           {"height_range", number(m.max_height_range)}})},
         {"timing", group({{"step_duration", number(m.step_duration)},
                           {"nominal_step_length", number(m.nominal_step_length)},
                           {"slow_per_metre", number(m.slow_per_metre)},
                           {"slow_per_metre_height", number(m.slow_per_metre_height)}})},
         {"camera_height", YamlReader::Handler([&](const YAML::Node& n, const std::string& f) { m.camera_height = r.get<double>(n, f); })},
         {"head", head},
         {"actions", actions}});
  if (m.name.empty()) r.fail("name", "is missing");
  m.validate(path);
  return m;
}

std::string robotFile(const std::string& name) { return std::string(SENSABLE_ROBOTS_DIR) + "/" + name + ".yaml"; }

}  // namespace sensable::robots
