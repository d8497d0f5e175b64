#include "engine/visibility/triangle_bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace sensable::visibility {
namespace {

constexpr std::uint32_t kLeafTriangles = 4;

// The entry parameter of the ray into the box, or kNoHit if it misses within t_max.
float slabEntry(const BvhNode& node, const Eigen::Vector3f& origin, const Eigen::Vector3f& inverse, float t_min, float t_max) {
  float enter = t_min, leave = t_max;
  for (int axis = 0; axis < 3; ++axis) {
    float t0 = (node.min[axis] - origin[axis]) * inverse[axis];
    float t1 = (node.max[axis] - origin[axis]) * inverse[axis];
    if (t0 > t1) std::swap(t0, t1);
    // A NaN (0 * inf: the ray lies on a slab's plane) must not close the interval.
    if (!(t0 <= enter)) enter = std::isnan(t0) ? enter : t0;
    if (!(t1 >= leave)) leave = std::isnan(t1) ? leave : t1;
    if (enter > leave) return TriangleBvh::kNoHit;
  }
  return enter;
}

}  // namespace

float rayTriangle(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, const Eigen::Vector3f& a,
                  const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
  const Eigen::Vector3f e1 = b - a, e2 = c - a;
  const Eigen::Vector3f h = direction.cross(e2);
  const float det = e1.dot(h);
  if (std::abs(det) < 1e-20f) return TriangleBvh::kNoHit;
  const float inv = 1.0f / det;
  const Eigen::Vector3f from_a = origin - a;
  const float u = from_a.dot(h) * inv;
  if (u < 0.0f || u > 1.0f) return TriangleBvh::kNoHit;
  const Eigen::Vector3f q = from_a.cross(e1);
  const float v = direction.dot(q) * inv;
  if (v < 0.0f || u + v > 1.0f) return TriangleBvh::kNoHit;
  return e2.dot(q) * inv;
}

TriangleBvh::TriangleBvh(const std::vector<Eigen::Vector3f>& corners) {
  const std::uint32_t triangles = std::uint32_t(corners.size() / 3);
  if (triangles == 0) return;
  std::vector<Eigen::Vector3f> centroids(triangles);
  for (std::uint32_t t = 0; t < triangles; ++t) centroids[t] = (corners[3 * t] + corners[3 * t + 1] + corners[3 * t + 2]) / 3.0f;
  std::vector<std::uint32_t> order(triangles);
  std::iota(order.begin(), order.end(), 0u);
  nodes_.reserve(2 * triangles);
  build(order, 0, triangles, corners, centroids);
  corners_.reserve(3 * triangles);
  for (std::uint32_t t : order)
    for (int k = 0; k < 3; ++k) corners_.push_back(corners[3 * t + k]);
}

std::uint32_t TriangleBvh::build(std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end,
                                 const std::vector<Eigen::Vector3f>& corners, const std::vector<Eigen::Vector3f>& centroids) {
  const std::uint32_t index = std::uint32_t(nodes_.size());
  nodes_.emplace_back();
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(kNoHit), hi = Eigen::Vector3f::Constant(-kNoHit);
  Eigen::Vector3f centre_lo = lo, centre_hi = hi;
  for (std::uint32_t i = begin; i < end; ++i) {
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(corners[3 * order[i] + k]);
      hi = hi.cwiseMax(corners[3 * order[i] + k]);
    }
    centre_lo = centre_lo.cwiseMin(centroids[order[i]]);
    centre_hi = centre_hi.cwiseMax(centroids[order[i]]);
  }
  nodes_[index].min = lo;
  nodes_[index].max = hi;
  Eigen::Index axis = 0;
  const float extent = (centre_hi - centre_lo).maxCoeff(&axis);
  if (end - begin <= kLeafTriangles || !(extent > 0)) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  const std::uint32_t middle = begin + (end - begin) / 2;
  std::nth_element(order.begin() + begin, order.begin() + middle, order.begin() + end,
                   [&](std::uint32_t a, std::uint32_t b) { return centroids[a][axis] < centroids[b][axis]; });
  build(order, begin, middle, corners, centroids);
  const std::uint32_t right = build(order, middle, end, corners, centroids);
  nodes_[index].first = right;
  nodes_[index].count = 0;
  return index;
}

float TriangleBvh::nearestHit(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_min, float t_max) const {
  return walk(origin, direction, t_min, t_max, false);
}

bool TriangleBvh::anyHit(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_min, float t_max) const {
  return walk(origin, direction, t_min, t_max, true) != kNoHit;
}

float TriangleBvh::walk(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_min, float t_max, bool any) const {
  if (nodes_.empty()) return kNoHit;
  const Eigen::Vector3f inverse = direction.cwiseInverse();
  float nearest = kNoHit;
  std::array<std::uint32_t, 64> stack{};
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t index = stack[--top];
    const BvhNode& node = nodes_[index];
    if (slabEntry(node, origin, inverse, t_min, std::min(t_max, nearest)) == kNoHit) continue;
    if (node.count == 0) {
      // The nearer child on top, so that its hits prune the other.
      std::uint32_t first = index + 1, second = node.first;
      const float t_first = slabEntry(nodes_[first], origin, inverse, t_min, t_max);
      const float t_second = slabEntry(nodes_[second], origin, inverse, t_min, t_max);
      if (t_second < t_first) std::swap(first, second);
      stack[top++] = second;
      stack[top++] = first;
      continue;
    }
    for (std::uint32_t t = node.first; t < node.first + node.count; ++t) {
      const float hit = rayTriangle(origin, direction, corners_[3 * t], corners_[3 * t + 1], corners_[3 * t + 2]);
      if (hit > t_min && hit < t_max && hit < nearest) {
        nearest = hit;
        if (any) return nearest;
      }
    }
  }
  return nearest;
}

}  // namespace sensable::visibility
