#pragma once
// What the walking loop's planner knows, when it does not get the simulator's truth:
// a perception system watches the simulated world at its own frame rate and hands the
// planner a map, the robot's pose and the goal (`perception:` in a walking scenario).
// The simulator compares what was perceived with the truth at every frame.
#include <Eigen/Core>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/maps/grid_map.h"
#include "engine/maps/obstacle.h"

namespace sensable::bench {

// The simulated world at one instant, as a camera would see it.
struct WorldView {
  double time = 0;
  const std::vector<maps::Obstacle>* obstacles = nullptr;  // the truth, with their motion
  maps::Pose2 robot;        // the body: the feet's midpoint and mean heading
  Eigen::Vector2d goal{0, 0};
};

// Perceived against true, over every frame of a run.
struct PerceptionAccuracy {
  // Metres: each confirmed track's reference point to its obstacle's, the true
  // outline's maps::referencePoint along the track's axis.
  std::vector<double> obstacle_errors;
  // Metres: how far the true outline of each obstacle the map has reaches out of the
  // map's outlines that meet it (0 when they cover it), per obstacle and frame in
  // which it is in full view, but for the ten frames after the experimenter moved it.
  std::vector<double> outline_shortfalls;
  // The same for obstacles partly under the robot's body, which hides them from the
  // camera: there the tracker predicts, and there the feet are.
  std::vector<double> hidden_outline_shortfalls;
  // Obstacle-frames in which the map has no outline meeting the true obstacle at all:
  // in full view, and partly under the body (the frames left out above left out here).
  int missed_obstacles = 0, hidden_missed_obstacles = 0;
  std::vector<double> robot_errors;     // metres, per frame the robot was seen
  std::vector<double> robot_yaw_errors; // radians
  std::vector<double> goal_errors;      // metres
  int frames = 0;
  int stray_tracks = 0;                 // track-frames over no obstacle (stale or false)
  int merged_tracks = 0;                // track-frames over several (touching markers make one blob)
  int robot_unseen = 0;                 // frames without both robot markers
  // Sensors that map the floor (head camera, range sensor), at each planning cycle's
  // last frame, over the floor cells in the sensor's view then: cells an obstacle
  // covers by more than a cell's width, how many of them the map has not marked, and
  // map cells marked more than a cell's width from every obstacle.
  long obstacle_cells = 0, obstacle_cells_missed = 0, false_obstacle_cells = 0, view_cells = 0;
  // Metres: a range sensor's height error per cell it has seen by a run's end.
  std::vector<double> height_errors;
  std::vector<double> frame_seconds;    // rendering and perception, per frame

  // Appends another run's figures to these.
  void merge(const PerceptionAccuracy& other);
};

class WalkPerception {
 public:
  virtual ~WalkPerception() = default;
  // Watches the world over (from, to], a frame at each multiple of the frame period;
  // `world(t)` gives the world at time t.
  virtual void observe(double from, double to, const std::function<WorldView(double)>& world) = 0;
  // The obstacles perceived now, on the simulation's clock (standing still when
  // `velocities` is false).
  virtual std::vector<maps::Obstacle> obstacles(bool velocities) const = 0;
  // The same as the sensor saw them, without the margins it adds for what it may have
  // missed: the planner's last resort when the margins leave no safe step.
  virtual std::vector<maps::Obstacle> seenObstacles(bool velocities) const { return obstacles(velocities); }
  // The floor as a sensor on the robot maps it, on the scenario's grid (height and
  // occupancy layers), for the planner to plan on instead of the scenario's terrain;
  // nullptr where the sensor tracks obstacles instead (obstacles()).
  virtual const maps::GridMap* terrain() const { return nullptr; }
  // The body in the latest frame, if seen there; nullopt also for sensors on the
  // robot, whose pose comes from its odometry.
  virtual std::optional<maps::Pose2> robot() const = 0;
  virtual std::optional<Eigen::Vector2d> goal() const = 0;  // the goal, as last seen; nullopt: the scenario's
  virtual const PerceptionAccuracy& accuracy() const = 0;
  // Whether the region of the floor is out of the sensor's sight in this world (the
  // scripted experimenter only pushes obstacles where they can be seen).
  virtual bool hides(const maps::Polygon& region, const WorldView& world) const = 0;
};

// How far the vertex of `outline` farthest out of every convex polygon of `covers`
// lies out of the nearest (0 if each vertex lies in one).
double shortfall(const maps::Polygon& outline, const std::vector<const maps::Polygon*>& covers);

}  // namespace sensable::bench
