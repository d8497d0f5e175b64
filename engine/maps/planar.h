#pragma once
// Planar geometry for maps and footstep planning: poses (x, y, yaw) and convex
// polygons, with the separating-axis test that checks footholds and swept swing legs
// against obstacles without rasterising them.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace sensable::maps {

struct Pose2 {
  double x = 0, y = 0, yaw = 0;
  Eigen::Vector2d position() const { return {x, y}; }
  // A point given in this pose's frame, in the parent frame.
  Eigen::Vector2d apply(const Eigen::Vector2d& local) const;
  // This pose followed by `local` (given in this pose's frame).
  Pose2 compose(const Pose2& local) const;
  // `other` in this pose's frame.
  Pose2 relative(const Pose2& other) const;
};

double wrapAngle(double radians);  // to (-pi, pi]

// A convex polygon, counter-clockwise.
using Polygon = std::vector<Eigen::Vector2d>;

Polygon rectangle(double half_x, double half_y);
Polygon transformed(const Polygon& polygon, const Pose2& pose);
Polygon convexHull(std::vector<Eigen::Vector2d> points);
// Grows a convex polygon by `margin` along each vertex's outward direction (a
// conservative offset of at least `margin` everywhere).
Polygon grown(const Polygon& polygon, double margin);
Eigen::AlignedBox2d bounds(const Polygon& polygon);
bool contains(const Polygon& polygon, const Eigen::Vector2d& p);
// Separating-axis test: true when the closed polygons share a point.
bool intersects(const Polygon& a, const Polygon& b);
// The separating-axis gap: the widest gap between the polygons' projections on any
// edge normal of either. Positive, it is a lower bound on their distance (equal to it
// unless the nearest points are two vertices); zero or less, they share a point.
double separation(const Polygon& a, const Polygon& b);
// Splits a simple polygon (either winding) into counter-clockwise triangles by ear
// clipping; refuses fewer than three vertices.
std::vector<Polygon> triangulate(const std::vector<Eigen::Vector2d>& outline);
double signedArea(const std::vector<Eigen::Vector2d>& outline);
// The centre of the smallest box along `angle` (radians) that holds the points.
Eigen::Vector2d extentCentre(const std::vector<Eigen::Vector2d>& outline, double angle);
// The area centroid of the points' convex hull (their mean if it has no area).
Eigen::Vector2d hullCentroid(const std::vector<Eigen::Vector2d>& outline);
// An obstacle's centre as the overhead camera measures it (see OverheadLocaliser):
// for a bar, at least three times as long along `angle` as it is wide, the centre of
// its extent; else the area centroid of its hull.
Eigen::Vector2d referencePoint(const std::vector<Eigen::Vector2d>& outline, double angle);

}  // namespace sensable::maps
