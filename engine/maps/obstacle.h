#pragma once
// Obstacles for footstep planning: oriented boxes, polygons or meshes seen from above,
// each a set of convex pieces with a top height, placed by a planar pose and moving
// with a constant linear and angular velocity (the Kalman filter's model, §4.6).
#include <Eigen/Core>

#include <string>
#include <vector>

#include "engine/maps/planar.h"

namespace sensable::maps {

struct ObstaclePiece {
  Polygon outline;  // convex, in the obstacle's frame
  double top = 0;   // metres above the floor
};

// What a foot may do with an obstacle: `Keepout` may not be stepped on (markers,
// furniture, moving things), `Terrain` is solid ground that may be (stair treads).
enum class ObstacleKind { Keepout, Terrain };

struct Obstacle {
  std::string name;
  ObstacleKind kind = ObstacleKind::Keepout;
  std::vector<ObstaclePiece> pieces;
  Pose2 pose;                          // at time 0
  Eigen::Vector2d velocity{0, 0};      // m/s, world frame
  double angular_velocity = 0;         // rad/s, about the obstacle's own origin

  bool moving() const { return velocity.squaredNorm() > 0 || angular_velocity != 0; }
  // The pose extrapolated to time t (seconds from time 0): exact for constant motion.
  Pose2 poseAt(double t) const;

  // Refuse non-finite values, empty outlines and negative heights, naming the obstacle.
  static Obstacle box(std::string name, double half_x, double half_y, double top, const Pose2& pose);
  // A simple polygon (either winding): one piece if it is convex, else its triangles.
  static Obstacle polygon(std::string name, const std::vector<Eigen::Vector2d>& outline, double top, const Pose2& pose);
  // A triangle mesh (vertices in the obstacle frame, z up), seen from above: each
  // non-degenerate triangle becomes a piece whose top is its highest vertex.
  static Obstacle mesh(std::string name, const std::vector<Eigen::Vector3d>& vertices,
                       const std::vector<Eigen::Vector3i>& triangles, const Pose2& pose);
};

}  // namespace sensable::maps
