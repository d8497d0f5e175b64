#pragma once
// A bounding-volume hierarchy over a triangle soup, for the nearest hit along a ray:
// the visibility engine's CPU reference and its ray-cast method. Built by median
// splits along the longest axis of the centroids' bounds; the nodes are flat, in
// depth-first order, so that a compute shader can walk the same arrays.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include <cstdint>
#include <limits>
#include <vector>

namespace sensable::visibility {

struct BvhNode {
  Eigen::Vector3f min, max;
  // A leaf holds triangles [first, first + count); an inner node (count 0) has its
  // left child next to it and its right child at `first`.
  std::uint32_t first = 0;
  std::uint32_t count = 0;
};

class TriangleBvh {
 public:
  static constexpr float kNoHit = std::numeric_limits<float>::infinity();

  TriangleBvh() = default;
  // Three corners per triangle.
  explicit TriangleBvh(const std::vector<Eigen::Vector3f>& corners);

  // The smallest t in (t_min, t_max) at which origin + t * direction meets a triangle
  // (either side), or kNoHit. The direction need not be a unit vector.
  float nearestHit(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_min, float t_max) const;
  // Whether the ray meets any triangle in (t_min, t_max): stops at the first.
  bool anyHit(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_min, float t_max) const;

  bool empty() const { return nodes_.empty(); }
  std::size_t triangleCount() const { return corners_.size() / 3; }
  const std::vector<BvhNode>& nodes() const { return nodes_; }
  // The triangles' corners in node order, three per triangle.
  const std::vector<Eigen::Vector3f>& corners() const { return corners_; }

 private:
  float walk(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_min, float t_max, bool any) const;
  std::uint32_t build(std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end,
                      const std::vector<Eigen::Vector3f>& corners, const std::vector<Eigen::Vector3f>& centroids);
  std::vector<BvhNode> nodes_;
  std::vector<Eigen::Vector3f> corners_;
};

// Moller-Trumbore: the ray parameter at which origin + t * direction meets the
// triangle (a, b, c), or kNoHit when it misses or runs in the triangle's plane.
float rayTriangle(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, const Eigen::Vector3f& a,
                  const Eigen::Vector3f& b, const Eigen::Vector3f& c);

}  // namespace sensable::visibility
