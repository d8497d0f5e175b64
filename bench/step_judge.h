#pragma once
// The walk simulation's judge of a taken step in the true static world, sharing no
// code with the planner's StepChecker (its box shortcuts, footprint rasterisation
// and ground cache): the soles and the swing's swept hull are sampled on a point
// grid of a quarter cell, each point reading the terrain's cell and the exact
// outlines of the standing obstacles. A planner bug that passes its own checker is
// then still a collision. Moving obstacles are judged apart (walk_sim.cpp samples
// them every millisecond).
#include <string>
#include <vector>

#include "engine/maps/grid_map.h"
#include "engine/maps/obstacle.h"
#include "planners/footstep/footstep_types.h"
#include "robots/robot_model.h"

namespace sensable::bench {

struct JudgedStep {
  std::string fault;  // why the step is unsafe, or empty
  double z = 0;       // where the landing sole rests: the highest ground under it
  double duration = 0;  // the swing's, by the robot's timing
  maps::Polygon swept;  // both soles' convex hull
};

JudgedStep judgeStep(const robots::RobotModel& robot, const maps::GridMap& terrain, const std::vector<maps::Obstacle>& standing,
                     const planners::Foothold& stance, const planners::Foothold& from, const maps::Pose2& landing);

}  // namespace sensable::bench
