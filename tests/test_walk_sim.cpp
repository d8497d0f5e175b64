// The closed walking loop: scenarios load strictly, runs avoid obstacles, the
// experimenter and the moving goal act, and a planner blind to velocities is hit;
// through the simulated overhead camera, the same holds with what it sees.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>

#include "bench/head_sensor_sim.h"
#include "bench/overhead_camera_sim.h"
#include "bench/walk_sim.h"
#include "engine/core/error.h"
#include "engine/maps/scene_height_map.h"
#include "engine/render/scene.h"
#include "support/files.h"
#include "support/gpu_test.h"

using namespace sensable;

namespace {

const char* kRoom = R"(name: small-room
robot: asimo
map: {min: [0, 0], max: [3, 2.5], resolution: 0.01}
start: [0.4, 1.25, 0]
goals: [[2.6, 1.25], [0.5, 0.5]]
goal_moves: true
duration: 30
obstacles:
  - {name: a, box: [0.3, 0.2], height: 0.01, pose: [1.4, 1.3, 20]}
  - {name: b, box: [0.25, 0.25], height: 0.01, pose: [2.0, 0.6, 0]}
  - {name: c, polygon: [[0, 0], [0.3, 0], [0, 0.25]], height: 0.01, pose: [0.8, 2.0, 0]}
experimenter: {every: 4, ahead: [2, 5], seed: 2}
planner: {budget: 0.1}
)";

const char* kBlade = R"(name: one-blade
robot: asimo
map: {min: [0, 0.78], max: [3.2, 2.22], resolution: 0.01}
start: [0.4, 1.5, 0]
goals: [[2.8, 1.5]]
duration: 40
obstacles:
  - {name: blade, box: [1.4, 0.06], height: 0.02, pose: [1.6, 1.5, 80], spin: -40}
stop_on_collision: true
planner: {budget: 0.3}
)";

// A scenario whose planning is charged at simulated time (expansions, not the wall
// clock), so that its runs are the same however busy the machine is.
bench::WalkScenario loadSimulated(const std::string& path) {
  bench::WalkScenario s = bench::loadWalkScenario(path);
  s.budget.clock = bench::PlanningBudget::Clock::Simulated;
  return s;
}

bench::WalkRun runScenario(const char* text, const std::string& name, bool velocities = true) {
  bench::WalkScenario s = loadSimulated(test::writeFile(name, text));
  s.velocities_known = velocities;
  return bench::simulateWalk(s, bench::flatTerrain(s), 0);
}

// The scenario seen through the overhead camera.
bench::WalkRun runWithCamera(const char* text, const std::string& name, const std::string& perception) {
  bench::WalkScenario s = loadSimulated(test::writeFile(name, std::string(text) + "perception: " + perception + "\n"));
  REQUIRE(s.perception.active());
  const bench::PerceptionFactory camera = [&](const std::vector<maps::Obstacle>& obstacles, const bench::WorldView& first) {
    return bench::makeOverheadCameraSim(test::context(), s, obstacles, first);
  };
  return bench::simulateWalk(s, bench::flatTerrain(s), 0, camera);
}

// The scenario seen through a sensor on the robot's head, on `terrain`.
bench::WalkRun runWithHeadSensor(bench::WalkScenario& s, const maps::GridMap& terrain) {
  REQUIRE(s.perception.onHead());
  const bench::PerceptionFactory sensor = [&](const std::vector<maps::Obstacle>& obstacles, const bench::WorldView& first) {
    return bench::makeHeadSensorSim(test::context(), s, obstacles, terrain, first);
  };
  return bench::simulateWalk(s, terrain, 0, sensor);
}

maps::GridMap stairsTerrain(const bench::WalkScenario& s) {
  const render::Scene scene = render::loadScene(s.terrain.scene);
  maps::SceneHeightOptions h;
  h.min = s.map_min, h.max = s.map_max, h.cell = s.resolution;
  h.ignore = {s.terrain.ignore.begin(), s.terrain.ignore.end()};
  return maps::renderHeightMap(test::context(), scene, h);
}

// A room walk that reached its goals, stepped on nothing, was pushed into, and saw.
void checkRoomWalk(const bench::WalkRun& run) {
  INFO(run.outcome);
  CHECK(run.collisions == 0);
  CHECK(run.success);
  CHECK(run.pushes > 0);
  REQUIRE(run.perception);
}

double quantile(std::vector<double> v, double q) {
  REQUIRE_FALSE(v.empty());
  std::sort(v.begin(), v.end());
  return v[std::size_t(q * double(v.size() - 1))];
}

}  // namespace

TEST_CASE("a walk through a room with a pushing experimenter and a moving goal steps on nothing", "[walk]") {
  const bench::WalkRun run = runScenario(kRoom, "room.yaml");
  CHECK(run.collisions == 0);
  CHECK(run.success);
  CHECK(run.pushes > 0);
  CHECK(run.goal_moves + run.goals_reached > 0);
  int steps = 0;
  for (const auto& s : run.steps) steps += !s.waited;
  CHECK(steps > 25);
}

TEST_CASE("a spinning blade is crossed when its velocity is known, and hits a planner blind to it", "[walk]") {
  const bench::WalkRun known = runScenario(kBlade, "blade.yaml");
  INFO(known.outcome);
  CHECK(known.success);
  CHECK(known.collisions == 0);
  const bench::WalkRun blind = runScenario(kBlade, "blade.yaml", false);
  INFO(blind.outcome);
  CHECK_FALSE(blind.success);
  REQUIRE(blind.collisions > 0);
  // The hit is a real contact, not the checks' 4 cm margin: the blade meets one of
  // the feet's true soles (the stance foot from the swing's start, or the landed
  // one) within the step and the next.
  const bench::WalkStep& hit = blind.steps.back();
  REQUIRE_FALSE(hit.collision.empty());
  const bench::WalkScenario s = bench::loadWalkScenario(test::writeFile("blade.yaml", kBlade));
  const maps::TimedMap world(bench::flatTerrain(s), blind.obstacles);
  planners::Stance feet = planners::Stance::standing(blind.start, s.robot.stance_width);
  for (std::size_t i = 0; i + 1 < blind.steps.size(); ++i)
    if (!blind.steps[i].waited) (blind.steps[i].foothold.foot == robots::Foot::Left ? feet.left : feet.right) = blind.steps[i].foothold;
  const maps::Polygon sole = s.robot.sole();
  bool contact = false;
  for (double t = hit.time; t <= hit.time + 2.0 && !contact; t += 0.001)
    for (const planners::Foothold* f : std::array<const planners::Foothold*, 3>{&feet.left, &feet.right, &hit.foothold})
      contact = contact || world.at(t).movingContact(maps::transformed(sole, f->pose));
  CHECK(contact);
}

TEST_CASE("short of a window through a blade, the robot stands where it cannot reach and plans longer", "[walk]") {
  // Steps planned in 1 ms (50 expansions) find no way through the blade; a second's
  // thought (50,000) does.
  std::string text = kBlade;
  text.replace(text.find("planner: {budget: 0.3}"), 22, "planner: {budget: 0.001, think_budget: 1}");
  bench::WalkScenario s = loadSimulated(test::writeFile("blade_think.yaml", text));
  const bench::WalkRun run = bench::simulateWalk(s, bench::flatTerrain(s), 0);
  INFO(run.outcome);
  CHECK(run.success);
  CHECK(run.collisions == 0);
  const Eigen::Vector2d hub(1.6, 1.5);
  const double blade_reach = std::hypot(0.7, 0.03);
  planners::Stance feet = planners::Stance::standing(run.start, s.robot.stance_width);
  int thoughts = 0;
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    const bench::WalkStep& step = run.steps[i];
    if (step.thought) {
      ++thoughts;
      CHECK(step.waited);
      for (const planners::Foothold* f : {&feet.left, &feet.right}) CHECK((f->pose.position() - hub).norm() > blade_reach);
      if (i + 1 < run.steps.size()) CHECK(run.steps[i + 1].time == Approx(step.time + 1.0));
      if (i > 0) CHECK_FALSE(run.steps[i - 1].thought);  // never twice in a row
    }
    if (!step.waited) (step.foothold.foot == robots::Foot::Left ? feet.left : feet.right) = step.foothold;
  }
  CHECK(thoughts >= 1);
}

TEST_CASE("scenario files are refused with the file and key", "[walk]") {
  auto load = [](const std::string& name, const std::string& text) { return bench::loadWalkScenario(test::writeFile(name, text)); };
  const std::string base = "robot: asimo\nmap: {min: [0, 0], max: [2, 2]}\nstart: [0.5, 0.5, 0]\n";
  CHECK_NOTHROW(load("ok.yaml", base + "goals: [[1.5, 1.5]]\n"));
  CHECK_THROWS_WITH(load("nogoal.yaml", base), Catch::Contains("nogoal.yaml: goals: is missing"));
  CHECK_THROWS_WITH(load("off.yaml", base + "goals: [[2.5, 1.5]]\n"), Catch::Contains("off.yaml: goals[0]: lies off the map"));
  CHECK_THROWS_WITH(load("key.yaml", base + "goals: [[1, 1]]\nwind: 3\n"), Catch::Contains("key.yaml: wind: is not a scenario setting"));
  CHECK_THROWS_WITH(load("shape.yaml", base + "goals: [[1, 1]]\nobstacles: [{pose: [1, 1, 0]}]\n"),
                    Catch::Contains("obstacles[0]: needs exactly one of box and polygon"));
  CHECK_THROWS_WITH(load("robot.yaml", "robot: robots/none.yaml\nmap: {min: [0, 0], max: [2, 2]}\nstart: [0, 0, 0]\ngoals: [[1, 1]]\n"),
                    Catch::Contains("none.yaml: robot file: does not exist"));
  CHECK_THROWS_WITH(load("budget.yaml", base + "goals: [[1, 1]]\nplanner: {budget: 0}\n"), Catch::Contains("budget.yaml: planner.budget"));
  CHECK_THROWS_WITH(load("clock.yaml", base + "goals: [[1, 1]]\nplanner: {clock: cpu}\n"),
                    Catch::Contains("clock.yaml: planner.clock: must be wall or simulated"));
  CHECK_THROWS_WITH(load("rate.yaml", base + "goals: [[1, 1]]\nplanner: {clock: simulated, expansion_rate: 0}\n"),
                    Catch::Contains("rate.yaml: planner.expansion_rate"));
  const bench::WalkScenario simulated = load("simulated.yaml", base + "goals: [[1, 1]]\nplanner: {budget: 0.2, clock: simulated, expansion_rate: 1000}\n");
  CHECK(simulated.budget.termination(simulated.budget.step).expansions == 200);
  CHECK_FALSE(simulated.budget.termination(simulated.budget.step).usesClock());
  CHECK_THROWS_WITH(load("pose.yaml", base + "goals: [[1, 1]]\nobstacles: [{box: [1, 1], pose: [1, 1]}]\n"),
                    Catch::Contains("obstacles[0].pose: must be a list of 3 numbers"));
  // Perception blocks: each file, its block and the message's start.
  const std::vector<std::array<std::string, 3>> perception{
      {"sonar.yaml", "sonar", "perception.type: must be"},
      {"kind.yaml", "lidar", "perception.type: must be none, overhead-camera, head-camera-homography or range-sensor"},
      {"odd.yaml", "{type: overhead-camera, size: [322, 240]}", "perception.size: width must be a multiple of 4"},
      {"low.yaml", "{type: overhead-camera, camera_height: 1.0}", "perception.camera_height"},
      {"lens.yaml", "{type: overhead-camera, distortion: [0.1]}", "perception.distortion: needs 4, 5 or 8"},
      {"margin.yaml", "{type: overhead-camera, plan_margin: -0.01}", "perception.plan_margin: must be in [0, 0.2] m"},
      {"pitch.yaml", "{type: head-camera-homography, pitch: 100}", "perception.pitch: must be in [0, 90] degrees below the horizon"},
      {"tof.yaml", "{type: range-sensor, depth_noise: -1}", "perception.depth_noise"}};
  for (const auto& [file, block, message] : perception)
    CHECK_THROWS_WITH(load(file, base + "goals: [[1, 1]]\nperception: " + block + "\n"), Catch::Contains(file + ": " + message));
  // View blocks (perception-aware planning): each needs a terrain scene, a target and known terms.
  const std::string stairs = "terrain: {scene: " + std::string(SENSABLE_SCENES_DIR) + "/stairs_white.json}\n";
  const std::vector<std::array<std::string, 3>> views{
      {"view_key.yaml", stairs + "view: {target: stairs, colour: red}", "view.colour: is not a scenario setting"},
      {"view_term.yaml", stairs + "view: {target: stairs, aware: [visibility, smell]}", "view.aware: 'smell' is not a view term"},
      {"view_target.yaml", stairs + "view: {aware: [visibility]}", "view.target: is missing"},
      {"view_size.yaml", stairs + "view: {target: stairs, query_size: [8, 8]}", "view.query_size: must be [width, height]"},
      {"view_flat.yaml", "view: {target: stairs}", "view: needs terrain.scene"}};
  for (const auto& [file, block, message] : views)
    CHECK_THROWS_WITH(load(file, base + "goals: [[1, 1]]\n" + block + "\n"), Catch::Contains(file + ": " + message));
  const bench::WalkScenario viewed = load("view.yaml", base + "goals: [[1, 1]]\n" + stairs + "view: {target: stairs, aim: [0.75, 0, 0.45], unaware: [visibility]}\n");
  REQUIRE(viewed.view);
  CHECK(viewed.view->aware == std::vector<planners::ViewTerm>{planners::ViewTerm::Visibility});
  CHECK(viewed.view->task.aim->z() == Approx(0.45));
  // A head sensor sits at the robot's camera height: no overhead camera height applies.
  CHECK_NOTHROW(load("head.yaml", base + "goals: [[1, 1]]\nperception: {type: range-sensor, camera_height: 1.0}\n"));
}

GPU_TEST_CASE("HRP-2 climbs the rendered stairs to stand on the top tread", "[walk][render]") {
  bench::WalkScenario s = loadSimulated(std::string(SENSABLE_SCENES_DIR) + "/walk/hrp2_stairs.yaml");
  const maps::GridMap terrain = stairsTerrain(s);
  const bench::WalkRun run = bench::simulateWalk(s, terrain, 0);  // straight on, 1 m away
  INFO(run.outcome);
  CHECK(run.success);
  CHECK(run.collisions == 0);
  // Every foothold on one level: the floor or a tread.
  for (const bench::WalkStep& step : run.steps) {
    if (step.waited) continue;
    const double z = step.foothold.z;
    CHECK(std::abs(z - 0.15 * std::round(z / 0.15)) < 0.005);
  }
}

GPU_TEST_CASE("through the overhead camera, the room walk steps on nothing and sees its markers within 2 cm", "[walk][overhead][gpu]") {
  const bench::WalkRun run = runWithCamera(kRoom, "room_camera.yaml", "{type: overhead-camera, size: [320, 240], camera_height: 3.5, fps: 12.5, morphology: [0, 1]}");
  checkRoomWalk(run);
  const bench::PerceptionAccuracy& a = *run.perception;
  CHECK(a.frames >= int(30 * 12.5));
  CHECK(a.robot_unseen == 0);
  CHECK(quantile(a.obstacle_errors, 0.5) < 0.01);
  CHECK(quantile(a.obstacle_errors, 0.95) < 0.02);
  CHECK(quantile(a.robot_errors, 0.95) < 0.01);  // measured 4.1 mm
  CHECK(quantile(run.stance_errors, 1.0) < 0.02);  // the feet, placed from the backpack markers
  // The map covers the markers in full view (pushes aside), the triangle's acute tips
  // too: the scenario has no opening, which at 1.6 cm pixels cut them by 3 cm.
  CHECK(quantile(a.outline_shortfalls, 0.99) == 0.0);
  CHECK(quantile(a.outline_shortfalls, 1.0) < 0.005);
  CHECK(a.missed_obstacles == 0);  // a marker the map lacks entirely has no shortfall to score
}

GPU_TEST_CASE("through the overhead camera, the blade's motion is learnt and it is crossed", "[walk][overhead][gpu]") {
  const bench::WalkRun run = runWithCamera(kBlade, "blade_camera.yaml", "{type: overhead-camera, size: [640, 320], camera_height: 4, morphology: [0, 1]}");
  INFO(run.outcome);
  CHECK(run.success);
  CHECK(run.collisions == 0);
  REQUIRE(run.perception);
  CHECK(quantile(run.perception->obstacle_errors, 0.95) < 0.004);  // measured 0.8 mm
  CHECK(run.perception->stray_tracks == 0);
  CHECK(run.perception->missed_obstacles == 0);
}

GPU_TEST_CASE("through the head camera's floor mosaic, the room walk steps on nothing and maps its markers", "[walk][perception][gpu]") {
  bench::WalkScenario s = loadSimulated(test::writeFile(
      "room_head.yaml", std::string(kRoom) + "perception: {type: head-camera-homography, size: [320, 240], fps: 10, pitch: 40}\n"));
  const bench::WalkRun run = runWithHeadSensor(s, bench::flatTerrain(s));
  checkRoomWalk(run);
  const bench::PerceptionAccuracy& a = *run.perception;
  CHECK(a.frames >= 290);
  REQUIRE(a.obstacle_cells > 1000);  // markers were in view, and were scored
  CHECK(double(a.obstacle_cells_missed) < 0.02 * double(a.obstacle_cells));
  CHECK(double(a.false_obstacle_cells) < 0.002 * double(a.view_cells));
}

// The planner keeps its footholds 2 cm clear of the edges the perceived map shows
// (perception.ground_margin): without it the run steps onto a riser's edge. The climb
// itself is not asked for: on the range sensor's map the planner runs out of budget
// beside the stairs from most starts (5 to 7 of the 15, on any clock or rate; issue
// 23's note), a weakness of planning in a partly seen world, not of the map.
GPU_TEST_CASE("HRP-2 walks onto the stairs of its range sensor's height map without stepping on an edge", "[walk][perception][gpu]") {
  bench::WalkScenario s = loadSimulated(std::string(SENSABLE_SCENES_DIR) + "/walk/hrp2_stairs.yaml");
  s.perception.type = "range-sensor";
  REQUIRE(s.perception.ground_margin == 0.02);
  const maps::GridMap terrain = stairsTerrain(s);
  const bench::WalkRun run = runWithHeadSensor(s, terrain);  // straight on, 1 m away
  INFO(run.outcome);
  CHECK(run.collisions == 0);
  const auto on_stairs = std::count_if(run.steps.begin(), run.steps.end(), [](const bench::WalkStep& w) { return !w.waited && w.foothold.z > 0.1; });
  CHECK(on_stairs >= 2);  // it got onto the treads, where the edges are
  REQUIRE(run.perception);
  const std::vector<double>& e = run.perception->height_errors;
  REQUIRE(e.size() > 10000);
  // A cell keeps its highest return (§5.2), and the highest of a cell's noisy returns
  // lies above their mean: by about 1.5 sigma of the sensor's 5 mm for ten returns.
  CHECK(quantile(e, 0.5) < 0.01);
  CHECK(quantile(e, 0.95) < 0.015);
}
