#pragma once
// A closed-loop walking scenario for `sensable sim walk SCENARIO.yaml`: the robot, the
// map, obstacles and how they move, the goal and how it moves, the planner's options
// and how many runs to make. For example:
//
//   name: asimo-room
//   robot: asimo                      # robots/<name>.yaml, or a path to a robot file
//   map: {min: [0, 0], max: [5, 4], resolution: 0.01}
//   terrain: {scene: ../stairs_white.json, ignore: [floor]}   # optional: the height map of a scene
//   start: [0.5, 2.0, 0]              # x, y, yaw in degrees of the feet's centre
//   starts: [[..], ..]                # or one run per start
//   goals: [[4.5, 2.0], [0.6, 0.6]]   # visited in turn; a list of one ends the run on arrival
//   goal_tolerance: 0.2
//   goal_both_feet: false             # true: the feet's midpoint must be there (standing on a tread)
//   goal_moves: true                  # the goal jumps to the next one when the robot is 2 steps from it
//   duration: 600                     # simulated seconds at most
//   obstacles:
//     - {name: a, box: [0.3, 0.2], height: 0.01, pose: [2, 2, 30]}          # full sizes, metres
//     - {name: b, polygon: [[0, 0], [0.4, 0], [0, 0.3]], height: 0.3, pose: [3, 1, 0],
//        velocity: [0.1, 0], spin: 45, kind: keepout}                          # spin in degrees per second
//   experimenter: {every: 6, ahead: [3, 8], seed: 1}   # every N steps an obstacle is pushed onto the plan
//   randomise: {seed: 7, spin: [20, 60], reverse: true, phase: true, keep: [2, 4]}  # per run, moving obstacles
//   runs: 40
//   velocities_known: true            # false: the planner sees obstacles where they are, standing still
//   stop_on_collision: true
//   planner: {budget: 0.5, first_budget: 2, anytime: true, weight: 2.5, lattice: 0.01, heuristic: dijkstra,
//             moving_time_margin: 0, moving_spread: [0, 0], clock: wall, expansion_rate: 50000,
//             torso_guide: {cell: 0.1, headings: 24}, ground_margin: 0}
//                                     # budgets are seconds; clock: wall plans against the clock;
//                                     # simulated charges expansion_rate expansions a second instead,
//                                     # so that a run is the same on any machine under any load
//                                     # first_budget: before the first step, while the robot stands
//                                     # think_budget: how long the robot may stand and plan where no
//                                     # mover can reach it, when a step's budget found no way (0: never)
//                                     # moving_time_margin: s either side a foot must be clear of movers
//                                     # moving_spread: [m/s, most m] further, by how far ahead predicted
//                                     # ground_margin: flat ground round each sole, metres
//                                     # torso_guide: a cost-to-go over torso heading for view terms
//                                     # (planners/footstep/torso_guide.h); absent: none
//   success: {top_tread: 0.45}        # optional: reaching the goal also needs both feet at this height
//   perception: overhead-camera       # optional: the planner sees through a simulated camera, or
//   perception: {type: overhead-camera, size: [640, 480], camera_height: 4, distortion: [-0.05, 0.01],
//                noise: 2, fps: 25, seed: 1, obstacle_height: 0.02, body: [0.18, 0.24, 1.1], morphology: [1, 1],
//                plan_margin: 0.02}
//                                     # body: the robot seen from above, half length, half width, height
//                                     # morphology: opening and closing radii, pixels
//                                     # plan_margin: obstacles grown for planning, not for keeping a plan
//   perception: {type: head-camera-homography, size: [320, 240], fps: 10, field_of_view: 60, pitch: 45}
//   perception: {type: range-sensor, size: [176, 144], fps: 10, field_of_view: 44, pitch: 40,
//                depth_noise: 0.005, max_range: 5, ground_margin: 0.02}
//                                     # ground_margin: footholds need flat perceived ground this far
//                                     # round the sole, metres (PlannerOptions::ground_margin)
//                                     # sensors on the robot's head, at its camera_height (head_sensor_sim.h)
//   view: {target: stairs, aim: [0.75, 0, 0.45], low_cost_on_target: true, aware: [visibility, occlusion],
//          unaware: [visibility], query_size: [160, 120], covariance_limit: 0.02, replan: false}
//                                     # optional: keep an object of terrain.scene in view (planners/perception/
//                                     # view_task.h); aim defaults to the object's centre, aware to
//                                     # [visibility], unaware to []; terms: visibility, occlusion, covariance
//
// Paths are relative to the scenario file. Unknown keys, wrong types and impossible
// values are refused with the file and the key.
#include <optional>
#include <string>
#include <vector>

#include "engine/maps/obstacle.h"
#include "planners/footstep/footstep_planner.h"
#include "planners/perception/view_terms.h"
#include "robots/robot_model.h"

namespace sensable::bench {

struct WalkTerrain {
  std::string scene;  // empty: a flat floor
  std::vector<std::string> ignore, keepout;
};

struct Experimenter {
  int every = 0;  // steps between pushes; 0: nobody pushes
  int ahead_min = 3, ahead_max = 8;
  unsigned seed = 1;
  double clearance = 0.4;  // never pushes an obstacle within this of the robot's feet
};

struct Randomise {
  unsigned seed = 1;
  double spin_min = 0, spin_max = 0;  // rad/s magnitudes
  bool reverse = false, phase = false;
  int keep_min = 0, keep_max = 0;  // moving obstacles kept per run (0: all)
};

// How the planner learns the world (thesis chapters 4 and 5). `none`: the simulator
// hands it the truth. `overhead-camera`: a camera above the middle of the map, looking
// straight down, sees coloured markers on the obstacles, the robot's backpack and
// the goal (bench/overhead_camera_sim.h).
struct PerceptionSettings {
  std::string type = "none";  // none | overhead-camera | head-camera-homography | range-sensor
  int width = 640, height = 480;
  double camera_height = 4.0;  // metres above the floor
  std::vector<double> distortion{-0.05, 0.01, 0, 0, 0};
  double noise = 2.0;          // Gaussian, gray levels
  double fps = 25;
  unsigned seed = 1;
  double obstacle_height = 0.02;  // what a tracked marker is taken to be, metres
  double body_half_length = 0.18, body_half_width = 0.24, body_height = 1.1;  // backpack markers on top
  // The masks' opening and closing radii. A bar only a few pixels wide needs no
  // opening: 4:2:2 chroma, shared by pixel pairs, narrows it to two pixels where its
  // edge crosses a pair, and an opening cuts it there.
  int open_radius = 1, close_radius = 1;
  // The planner plans in the perceived obstacles grown by this, metres, and keeps a
  // plan while it stays safe in the ungrown ones (PlanningProblem::check_map): from
  // frame to frame estimates move by millimetres, which broke plans made beside them.
  double plan_margin = 0.02;
  // Sensors on the robot's head (at the robot's camera_height): the horizontal field
  // of view and the pitch below the horizon, degrees; a range sensor's noise (one
  // sigma) and farthest return, metres.
  double field_of_view = 60, pitch = 45;
  double depth_noise = 0.005, max_range = 5;
  // Footholds need flat perceived ground this far round the sole (see
  // PlannerOptions::ground_margin): the map's error at a step's edge.
  double ground_margin = 0;
  bool active() const { return type != "none"; }
  bool onHead() const { return type == "head-camera-homography" || type == "range-sensor"; }
};

// Refuses an unknown type and impossible values, naming `source` and the field.
void validatePerception(const PerceptionSettings& settings, const std::string& source);

// How long the robot plans, in simulated seconds, and how that is charged.
struct PlanningBudget {
  enum class Clock { Wall, Simulated };
  double step = 0.5;   // each plan, made while the last step is taken
  double first = 0;    // before the first step (0: the same as every step's)
  double think = 0;    // standing where no mover comes, after a partial plan (0: never)
  Clock clock = Clock::Wall;
  double expansion_rate = 50'000;  // expansions charged as a second of simulated planning

  // The planner's termination for `seconds` of planning on this clock.
  planners::Termination termination(double seconds) const;
  // A clock by its name in scenario files and on the command line, and back.
  static std::optional<Clock> clockNamed(const std::string& name);
  static const char* name(Clock clock);
};

// Perception-aware planning (thesis ch. 8): an object of the terrain scene to keep
// in view, and the terms of the aware plan and of the unaware one it is compared with.
struct ViewSettings {
  planners::ViewTask task;
  std::vector<planners::ViewTerm> aware{planners::ViewTerm::Visibility}, unaware;
  // The closed loop replans at every step from the localised feet (thesis §8.7): the
  // bench then compares that with the same plan walked as first made.
  bool replan = false;
};

struct WalkScenario {
  std::string name, path;
  robots::RobotModel robot;
  Eigen::Vector2d map_min{0, 0}, map_max{1, 1};
  double resolution = 0.01;
  WalkTerrain terrain;
  std::vector<maps::Pose2> starts;
  std::vector<Eigen::Vector2d> goals;
  double goal_tolerance = 0.2;
  bool goal_both_feet = false;
  bool goal_moves = false;
  double duration = 60;
  std::vector<maps::Obstacle> obstacles;
  Experimenter experimenter;
  std::optional<Randomise> randomise;
  int runs = 1;
  bool velocities_known = true;
  bool stop_on_collision = false;
  std::optional<double> top_tread;  // success needs both feet at this height (stairs)
  planners::PlannerOptions planner;  // its termination is set from `budget` for each plan
  PlanningBudget budget;
  PerceptionSettings perception;
  std::optional<ViewSettings> view;
};

WalkScenario loadWalkScenario(const std::string& path);

}  // namespace sensable::bench
