#include "bench/walk_scenario.h"

#include <cmath>
#include <filesystem>
#include <numbers>

#include "engine/core/error.h"
#include "engine/core/file_exists.h"
#include "engine/core/yaml_reader.h"

namespace sensable::bench {
namespace {

constexpr double kDegrees = std::numbers::pi / 180;

using Handler = YamlReader::Handler;

std::vector<double> numbers(const YamlReader& r, const YAML::Node& n, const std::string& f, std::size_t count) {
  if (!n.IsSequence() || n.size() != count) r.fail(f, "must be a list of " + std::to_string(count) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) {
    out.push_back(r.get<double>(n[i], f));
    if (!std::isfinite(out.back())) r.fail(f, "must be finite");
  }
  return out;
}

maps::Pose2 pose(const YamlReader& r, const YAML::Node& n, const std::string& f) {
  const auto v = numbers(r, n, f, 3);
  return {v[0], v[1], v[2] * kDegrees};
}

Eigen::Vector2d point(const YamlReader& r, const YAML::Node& n, const std::string& f) {
  const auto v = numbers(r, n, f, 2);
  return {v[0], v[1]};
}

maps::Obstacle obstacle(const YamlReader& r, const YAML::Node& n, const std::string& f, std::size_t index) {
  if (!n.IsMap()) r.fail(f, "must be a mapping");
  std::string name = "obstacle " + std::to_string(index + 1), kind = "keepout";
  std::optional<Eigen::Vector2d> box;
  std::vector<Eigen::Vector2d> outline;
  double height = 0.01, spin = 0;
  maps::Pose2 where;
  Eigen::Vector2d velocity(0, 0);
  r.map(n, f,
        {{"name", Handler([&](const YAML::Node& v, const std::string& k) { name = r.get<std::string>(v, k); })},
         {"box", Handler([&](const YAML::Node& v, const std::string& k) { box = point(r, v, k); })},
         {"polygon", Handler([&](const YAML::Node& v, const std::string& k) {
            if (!v.IsSequence()) r.fail(k, "must be a list of [x, y]");
            for (std::size_t i = 0; i < v.size(); ++i) outline.push_back(point(r, v[i], k + "[" + std::to_string(i) + "]"));
          })},
         {"height", Handler([&](const YAML::Node& v, const std::string& k) { height = r.get<double>(v, k); })},
         {"pose", Handler([&](const YAML::Node& v, const std::string& k) { where = pose(r, v, k); })},
         {"velocity", Handler([&](const YAML::Node& v, const std::string& k) { velocity = point(r, v, k); })},
         {"spin", Handler([&](const YAML::Node& v, const std::string& k) { spin = r.get<double>(v, k) * kDegrees; })},
         {"kind", Handler([&](const YAML::Node& v, const std::string& k) { kind = r.get<std::string>(v, k); })}});
  if (box.has_value() == !outline.empty()) r.fail(f, "needs exactly one of box and polygon");
  if (kind != "keepout" && kind != "terrain") r.fail(f + ".kind", "must be keepout or terrain");
  maps::Obstacle o;
  try {
    o = box ? maps::Obstacle::box(name, box->x() / 2, box->y() / 2, height, where) : maps::Obstacle::polygon(name, outline, height, where);
  } catch (const InputError& e) {
    r.fail(f, e.what());
  }
  o.kind = kind == "terrain" ? maps::ObstacleKind::Terrain : maps::ObstacleKind::Keepout;
  o.velocity = velocity;
  o.angular_velocity = spin;
  if (o.moving() && o.kind == maps::ObstacleKind::Terrain) r.fail(f, "a moving obstacle must be keepout");
  return o;
}

void plannerOptions(const YamlReader& r, const YAML::Node& n, const std::string& f, planners::PlannerOptions& p, PlanningBudget& budget) {
  auto number = [&r](double& out) { return Handler([&r, &out](const YAML::Node& v, const std::string& k) { out = r.get<double>(v, k); }); };
  r.map(n, f,
        {{"budget", number(budget.step)},
         {"first_budget", number(budget.first)},
         {"think_budget", number(budget.think)},
         {"clock", Handler([&](const YAML::Node& v, const std::string& k) {
            const auto clock = PlanningBudget::clockNamed(r.get<std::string>(v, k));
            if (!clock) r.fail(k, "must be wall or simulated");
            budget.clock = *clock;
          })},
         {"expansion_rate", number(budget.expansion_rate)},
         {"anytime", Handler([&](const YAML::Node& v, const std::string& k) { p.anytime = r.get<bool>(v, k); })},
         {"weight", Handler([&](const YAML::Node& v, const std::string& k) {
            p.weight = p.anytime_weight = r.get<double>(v, k);
          })},
         {"lattice", number(p.lattice)},
         {"ground_margin", number(p.ground_margin)},
         {"time_resolution", number(p.time_resolution)},
         {"moving_time_margin", number(p.moving_time_margin)},
         {"moving_spread", Handler([&](const YAML::Node& v, const std::string& k) {
            const auto pair = r.get<std::vector<double>>(v, k);
            if (pair.size() != 2) r.fail(k, "must be [metres a second, most metres]");
            p.moving_spread_rate = pair[0], p.moving_spread_max = pair[1];
          })},
         {"torso_guide", Handler([&](const YAML::Node& v, const std::string& k) {
            p.torso_guide.enabled = true;
            r.map(v, k,
                  {{"cell", number(p.torso_guide.cell)},
                   {"headings", Handler([&](const YAML::Node& m, const std::string& g) { p.torso_guide.heading_bins = r.get<int>(m, g); })}});
            if (!(p.torso_guide.cell >= 0.02 && p.torso_guide.cell <= 1)) r.fail(k + ".cell", "must be in [0.02, 1] m");
            if (p.torso_guide.heading_bins < 4 || p.torso_guide.heading_bins > 360) r.fail(k + ".headings", "must be 4 to 360 bins");
          })},
         {"heuristic", Handler([&](const YAML::Node& v, const std::string& k) {
            const std::string h = r.get<std::string>(v, k);
            if (h != "dijkstra" && h != "euclidean") r.fail(k, "must be dijkstra or euclidean");
            p.heuristic.kind = h == "dijkstra" ? planners::HeuristicKind::Dijkstra : planners::HeuristicKind::Euclidean;
          })}});
  if (!(budget.step > 0) || !std::isfinite(budget.step)) r.fail(f + ".budget", "must be positive seconds");
  if (!(p.ground_margin >= 0 && p.ground_margin <= 0.1)) r.fail(f + ".ground_margin", "must be in [0, 0.1] m");
  if (!(budget.first >= 0) || !std::isfinite(budget.first)) r.fail(f + ".first_budget", "must be finite and not negative");
  if (!(budget.think >= 0) || !std::isfinite(budget.think)) r.fail(f + ".think_budget", "must be finite and not negative");
  if (!(budget.expansion_rate >= 1) || !std::isfinite(budget.expansion_rate))
    r.fail(f + ".expansion_rate", "must be at least 1 expansion a second");
  try {
    p.termination = budget.termination(budget.step);
    planners::FootstepPlanner check(p);
  } catch (const InputError& e) {
    r.fail(f, e.what());
  }
}

PerceptionSettings perception(const YamlReader& r, const YAML::Node& n, const std::string& f) {
  PerceptionSettings p;
  if (n.IsScalar()) {
    p.type = r.get<std::string>(n, f);
    return p;
  }
  auto number = [&r](double& out) { return Handler([&r, &out](const YAML::Node& v, const std::string& k) { out = r.get<double>(v, k); }); };
  r.map(n, f,
        {{"type", Handler([&](const YAML::Node& v, const std::string& k) { p.type = r.get<std::string>(v, k); })},
         {"size", Handler([&](const YAML::Node& v, const std::string& k) {
            const auto wh = numbers(r, v, k, 2);
            if (wh[0] != std::floor(wh[0]) || wh[1] != std::floor(wh[1]) || wh[0] < 16 || wh[1] < 16 || wh[0] > 4096 || wh[1] > 4096)
              r.fail(k, "must be [width, height], whole pixels in [16, 4096]");
            p.width = int(wh[0]), p.height = int(wh[1]);
          })},
         {"camera_height", number(p.camera_height)},
         {"distortion", Handler([&](const YAML::Node& v, const std::string& k) { p.distortion = r.get<std::vector<double>>(v, k); })},
         {"noise", number(p.noise)},
         {"fps", number(p.fps)},
         {"seed", Handler([&](const YAML::Node& v, const std::string& k) { p.seed = r.get<unsigned>(v, k); })},
         {"obstacle_height", number(p.obstacle_height)},
         {"plan_margin", number(p.plan_margin)},
         {"field_of_view", number(p.field_of_view)},
         {"pitch", number(p.pitch)},
         {"depth_noise", number(p.depth_noise)},
         {"max_range", number(p.max_range)},
         {"ground_margin", number(p.ground_margin)},
         {"body", Handler([&](const YAML::Node& v, const std::string& k) {
            const auto b = numbers(r, v, k, 3);
            p.body_half_length = b[0], p.body_half_width = b[1], p.body_height = b[2];
          })},
         {"morphology", Handler([&](const YAML::Node& v, const std::string& k) {
            const auto m = numbers(r, v, k, 2);
            if (m[0] != std::floor(m[0]) || m[1] != std::floor(m[1]) || m[0] < 0 || m[1] < 0 || m[0] > 4 || m[1] > 4)
              r.fail(k, "must be [open, close], whole radii in [0, 4] pixels");
            p.open_radius = int(m[0]), p.close_radius = int(m[1]);
          })}});
  return p;
}

std::vector<planners::ViewTerm> viewTerms(const YamlReader& r, const YAML::Node& n, const std::string& f) {
  std::vector<planners::ViewTerm> out;
  for (const std::string& name : r.get<std::vector<std::string>>(n, f)) {
    const auto term = planners::viewTermNamed(name);
    if (!term) r.fail(f, "'" + name + "' is not a view term (visibility, occlusion or covariance)");
    out.push_back(*term);
  }
  return out;
}

ViewSettings view(const YamlReader& r, const YAML::Node& n, const std::string& f) {
  ViewSettings v;
  r.map(n, f,
        {{"target", Handler([&](const YAML::Node& m, const std::string& k) { v.task.target = r.get<std::string>(m, k); })},
         {"aim", Handler([&](const YAML::Node& m, const std::string& k) {
            const auto p = numbers(r, m, k, 3);
            v.task.aim = Eigen::Vector3d(p[0], p[1], p[2]);
          })},
         {"low_cost_on_target", Handler([&](const YAML::Node& m, const std::string& k) { v.task.low_cost_on_target = r.get<bool>(m, k); })},
         {"aware", Handler([&](const YAML::Node& m, const std::string& k) { v.aware = viewTerms(r, m, k); })},
         {"unaware", Handler([&](const YAML::Node& m, const std::string& k) { v.unaware = viewTerms(r, m, k); })},
         {"query_size", Handler([&](const YAML::Node& m, const std::string& k) {
            const auto p = numbers(r, m, k, 2);
            if (p[0] != std::floor(p[0]) || p[1] != std::floor(p[1]) || p[0] < 16 || p[1] < 16 || p[0] > 1024 || p[1] > 1024)
              r.fail(k, "must be [width, height], whole numbers of pixels from 16 to 1024");
            v.task.query_width = int(p[0]), v.task.query_height = int(p[1]);
          })},
         {"covariance_limit", Handler([&](const YAML::Node& m, const std::string& k) { v.task.covariance_limit = r.get<double>(m, k); })},
         {"replan", Handler([&](const YAML::Node& m, const std::string& k) { v.replan = r.get<bool>(m, k); })}});
  if (v.task.target.empty()) r.fail(f + ".target", "is missing");
  if (!(v.task.covariance_limit > 0) || !std::isfinite(v.task.covariance_limit)) r.fail(f + ".covariance_limit", "must be positive metres");
  return v;
}

}  // namespace

void validatePerception(const PerceptionSettings& p, const std::string& source) {
  auto fail = [&](const std::string& field, const std::string& problem) { throw InputError(source, "perception." + field, problem); };
  if (p.type != "none" && p.type != "overhead-camera" && !p.onHead())
    fail("type", "must be none, overhead-camera, head-camera-homography or range-sensor, not '" + p.type + "'");
  if (p.width % 4) fail("size", "width must be a multiple of 4 (UYVY frames, four mask bytes per word)");
  if (!p.onHead() && (!(p.camera_height > p.body_height) || !std::isfinite(p.camera_height)))
    fail("camera_height", "must be finite and above the robot's body");
  if (!(p.field_of_view >= 10 && p.field_of_view <= 150)) fail("field_of_view", "must be in [10, 150] degrees");
  if (!(p.pitch >= 0 && p.pitch <= 90)) fail("pitch", "must be in [0, 90] degrees below the horizon");
  if (!(p.depth_noise >= 0 && p.depth_noise <= 0.1)) fail("depth_noise", "must be in [0, 0.1] m");
  if (!(p.max_range > 0.2 && p.max_range <= 20)) fail("max_range", "must be in (0.2, 20] m");
  if (p.distortion.size() != 4 && p.distortion.size() != 5 && p.distortion.size() != 8) fail("distortion", "needs 4, 5 or 8 coefficients");
  for (double d : p.distortion)
    if (!std::isfinite(d)) fail("distortion", "must be finite");
  if (!(p.noise >= 0 && p.noise <= 50)) fail("noise", "must be in [0, 50] gray levels");
  if (!(p.fps > 0 && p.fps <= 120)) fail("fps", "must be in (0, 120]");
  if (!(p.obstacle_height > 0 && p.obstacle_height < 2)) fail("obstacle_height", "must be in (0, 2) m");
  if (!(p.body_half_length > 0 && p.body_half_width > 0 && p.body_height > 0) || p.body_height > 3)
    fail("body", "must be positive half length, half width and height (at most 3 m)");
  if (!(p.plan_margin >= 0 && p.plan_margin <= 0.2)) fail("plan_margin", "must be in [0, 0.2] m");
  if (!(p.ground_margin >= 0 && p.ground_margin <= 0.1)) fail("ground_margin", "must be in [0, 0.1] m");
}

planners::Termination PlanningBudget::termination(double seconds) const {
  if (clock == Clock::Wall) return planners::Termination::wallClock(seconds);
  return planners::Termination::expansionCount(std::max(1L, std::lround(seconds * expansion_rate)));
}

std::optional<PlanningBudget::Clock> PlanningBudget::clockNamed(const std::string& name) {
  if (name == "wall") return Clock::Wall;
  if (name == "simulated") return Clock::Simulated;
  return std::nullopt;
}

const char* PlanningBudget::name(Clock clock) { return clock == Clock::Wall ? "wall" : "simulated"; }

WalkScenario loadWalkScenario(const std::string& path) {
  const YAML::Node root = loadYamlFile(path, "walking scenario");
  const YamlReader r(path, "scenario setting");
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  auto relative = [&](const std::string& p) { return std::filesystem::path(p).is_absolute() ? p : (base / p).string(); };
  WalkScenario s;
  s.path = path;
  std::string robot;
  auto number = [&r](double& out) { return Handler([&r, &out](const YAML::Node& v, const std::string& k) { out = r.get<double>(v, k); }); };
  auto flag = [&r](bool& out) { return Handler([&r, &out](const YAML::Node& v, const std::string& k) { out = r.get<bool>(v, k); }); };
  auto range = [&r](int& lo, int& hi) {
    return Handler([&r, &lo, &hi](const YAML::Node& v, const std::string& k) {
      const auto p = numbers(r, v, k, 2);
      // Checked before the conversion: a double beyond int's range has no int value.
      if (p[0] != std::floor(p[0]) || p[1] != std::floor(p[1]) || p[0] < 0 || p[1] < p[0] || p[1] > 1e6)
        r.fail(k, "must be [low, high], whole numbers with 0 <= low <= high <= 1000000");
      lo = int(p[0]), hi = int(p[1]);
    });
  };
  r.map(root, "",
        {{"name", Handler([&](const YAML::Node& v, const std::string& k) { s.name = r.get<std::string>(v, k); })},
         {"robot", Handler([&](const YAML::Node& v, const std::string& k) { robot = r.get<std::string>(v, k); })},
         {"map", Handler([&](const YAML::Node& v, const std::string& k) {
            r.map(v, k,
                  {{"min", Handler([&](const YAML::Node& m, const std::string& f) { s.map_min = point(r, m, f); })},
                   {"max", Handler([&](const YAML::Node& m, const std::string& f) { s.map_max = point(r, m, f); })},
                   {"resolution", number(s.resolution)}});
          })},
         {"terrain", Handler([&](const YAML::Node& v, const std::string& k) {
            auto names = [&](std::vector<std::string>& out) {
              return Handler([&r, &out](const YAML::Node& m, const std::string& f) { out = r.get<std::vector<std::string>>(m, f); });
            };
            r.map(v, k,
                  {{"scene", Handler([&](const YAML::Node& m, const std::string& f) {
                      s.terrain.scene = relative(r.get<std::string>(m, f));
                      if (!fileExists(s.terrain.scene)) r.fail(f, s.terrain.scene + " does not exist");
                    })},
                   {"ignore", names(s.terrain.ignore)},
                   {"keepout", names(s.terrain.keepout)}});
          })},
         {"start", Handler([&](const YAML::Node& v, const std::string& k) { s.starts = {pose(r, v, k)}; })},
         {"starts", Handler([&](const YAML::Node& v, const std::string& k) {
            if (!v.IsSequence() || v.size() == 0) r.fail(k, "must be a list of [x, y, yaw]");
            s.starts.clear();
            for (std::size_t i = 0; i < v.size(); ++i) s.starts.push_back(pose(r, v[i], k + "[" + std::to_string(i) + "]"));
          })},
         {"goals", Handler([&](const YAML::Node& v, const std::string& k) {
            if (!v.IsSequence() || v.size() == 0) r.fail(k, "must be a list of [x, y]");
            for (std::size_t i = 0; i < v.size(); ++i) s.goals.push_back(point(r, v[i], k + "[" + std::to_string(i) + "]"));
          })},
         {"goal_tolerance", number(s.goal_tolerance)},
         {"goal_moves", flag(s.goal_moves)},
         {"goal_both_feet", flag(s.goal_both_feet)},
         {"duration", number(s.duration)},
         {"obstacles", Handler([&](const YAML::Node& v, const std::string& k) {
            if (!v.IsSequence()) r.fail(k, "must be a list");
            for (std::size_t i = 0; i < v.size(); ++i) s.obstacles.push_back(obstacle(r, v[i], k + "[" + std::to_string(i) + "]", i));
          })},
         {"experimenter", Handler([&](const YAML::Node& v, const std::string& k) {
            r.map(v, k,
                  {{"every", Handler([&](const YAML::Node& m, const std::string& f) { s.experimenter.every = r.get<int>(m, f); })},
                   {"ahead", range(s.experimenter.ahead_min, s.experimenter.ahead_max)},
                   {"seed", Handler([&](const YAML::Node& m, const std::string& f) { s.experimenter.seed = r.get<unsigned>(m, f); })},
                   {"clearance", number(s.experimenter.clearance)}});
          })},
         {"randomise", Handler([&](const YAML::Node& v, const std::string& k) {
            Randomise z;
            r.map(v, k,
                  {{"seed", Handler([&](const YAML::Node& m, const std::string& f) { z.seed = r.get<unsigned>(m, f); })},
                   {"spin", Handler([&](const YAML::Node& m, const std::string& f) {
                      const auto p = numbers(r, m, f, 2);
                      z.spin_min = p[0] * kDegrees, z.spin_max = p[1] * kDegrees;
                      if (z.spin_min < 0 || z.spin_max < z.spin_min) r.fail(f, "must be [low, high] degrees per second, 0 <= low <= high");
                    })},
                   {"reverse", flag(z.reverse)},
                   {"phase", flag(z.phase)},
                   {"keep", range(z.keep_min, z.keep_max)}});
            s.randomise = z;
          })},
         {"runs", Handler([&](const YAML::Node& v, const std::string& k) { s.runs = r.get<int>(v, k); })},
         {"velocities_known", flag(s.velocities_known)},
         {"stop_on_collision", flag(s.stop_on_collision)},
         {"success", Handler([&](const YAML::Node& v, const std::string& k) {
            r.map(v, k, {{"top_tread", Handler([&](const YAML::Node& m, const std::string& f) { s.top_tread = r.get<double>(m, f); })}});
          })},
         {"planner", Handler([&](const YAML::Node& v, const std::string& k) { plannerOptions(r, v, k, s.planner, s.budget); })},
         {"perception", Handler([&](const YAML::Node& v, const std::string& k) { s.perception = perception(r, v, k); })},
         {"view", Handler([&](const YAML::Node& v, const std::string& k) { s.view = view(r, v, k); })}});

  if (s.name.empty()) s.name = std::filesystem::path(path).stem().string();
  if (robot.empty()) r.fail("robot", "is missing");
  const std::string robot_path = robot.find('/') == std::string::npos && robot.find('.') == std::string::npos ? robots::robotFile(robot) : relative(robot);
  s.robot = robots::loadRobot(robot_path);
  if (!(s.resolution > 0) || s.resolution > 0.1) r.fail("map.resolution", "must be in (0, 0.1] m");
  if ((s.map_max.array() <= s.map_min.array()).any()) r.fail("map", "max must exceed min in x and y");
  if (s.starts.empty()) r.fail("start", "is missing");
  if (s.goals.empty()) r.fail("goals", "is missing");
  if (!(s.goal_tolerance > 0)) r.fail("goal_tolerance", "must be positive");
  if (!(s.duration > 0) || !std::isfinite(s.duration)) r.fail("duration", "must be positive");
  if (s.runs < 1 || s.runs > 1000) r.fail("runs", "must be in [1, 1000]");
  if (s.starts.size() > 1 && s.runs != 1 && s.runs != int(s.starts.size())) r.fail("runs", "must match the number of starts");
  if (s.starts.size() > 1) s.runs = int(s.starts.size());
  if (s.experimenter.every < 0) r.fail("experimenter.every", "must not be negative");
  validatePerception(s.perception, path);
  if (s.view && s.terrain.scene.empty()) r.fail("view", "needs terrain.scene: the scene whose object the robot keeps in view");
  for (std::size_t i = 0; i < s.goals.size(); ++i) {
    const Eigen::Vector2d& g = s.goals[i];
    if ((g.array() < s.map_min.array()).any() || (g.array() > s.map_max.array()).any())
      r.fail("goals[" + std::to_string(i) + "]", "lies off the map");
  }
  return s;
}

}  // namespace sensable::bench
