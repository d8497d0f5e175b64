#include "engine/render/shapes.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"

namespace sensable::render {
namespace {

// Two unit vectors completing `axis` (unit) to a right-handed frame.
void perpendiculars(const Eigen::Vector3f& axis, Eigen::Vector3f& u, Eigen::Vector3f& v) {
  const Eigen::Vector3f helper = std::abs(axis.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
  u = axis.cross(helper).normalized();
  v = axis.cross(u);
}

constexpr float kTwoPi = 6.28318530717958647692f;

}  // namespace

void appendPolygon(Mesh& mesh, const std::vector<Eigen::Vector3f>& polygon) {
  if (polygon.size() < 3) throw Error("a polygon needs at least three vertices");
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // Newell's method: robust for any planar polygon
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector3f& p = polygon[i];
    const Eigen::Vector3f& q = polygon[(i + 1) % polygon.size()];
    normal += Eigen::Vector3f((p.y() - q.y()) * (p.z() + q.z()), (p.z() - q.z()) * (p.x() + q.x()),
                              (p.x() - q.x()) * (p.y() + q.y()));
  }
  if (normal.norm() == 0) throw Error("a polygon has no area");
  normal.normalize();
  const auto first = static_cast<std::uint32_t>(mesh.positions.size());
  for (const Eigen::Vector3f& p : polygon) {
    mesh.positions.push_back(p);
    mesh.normals.push_back(normal);
  }
  for (std::uint32_t i = 1; i + 1 < polygon.size(); ++i) mesh.indices.insert(mesh.indices.end(), {first, first + i, first + i + 1});
}

Mesh cylinderSide(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius, int segments) {
  if (segments < 3) throw Error("a cylinder needs at least three segments");
  if (!(radius > 0)) throw Error("a cylinder needs a positive radius");
  const Eigen::Vector3f axis = b - a;
  if (axis.norm() == 0) throw Error("a cylinder needs two distinct axis points");
  Eigen::Vector3f u, v;
  perpendiculars(axis.normalized(), u, v);
  Mesh mesh;
  mesh.smooth = true;
  for (int i = 0; i < segments; ++i) {
    const float t = kTwoPi * static_cast<float>(i) / static_cast<float>(segments);
    const Eigen::Vector3f radial = std::cos(t) * u + std::sin(t) * v;
    mesh.positions.push_back(a + radius * radial);
    mesh.positions.push_back(b + radius * radial);
    mesh.normals.push_back(radial);
    mesh.normals.push_back(radial);
  }
  for (int i = 0; i < segments; ++i) {
    const auto a0 = static_cast<std::uint32_t>(2 * i), b0 = a0 + 1;
    const auto a1 = static_cast<std::uint32_t>(2 * ((i + 1) % segments)), b1 = a1 + 1;
    mesh.indices.insert(mesh.indices.end(), {a0, a1, b1, a0, b1, b0});  // outward, counter-clockwise
  }
  return mesh;
}

Mesh disc(const Eigen::Vector3f& centre, const Eigen::Vector3f& p1, const Eigen::Vector3f& p2, float radius, int segments) {
  if (segments < 3) throw Error("a circle needs at least three segments");
  if (!(radius > 0)) throw Error("a circle needs a positive radius");
  const Eigen::Vector3f normal = (p1 - centre).cross(p2 - centre);
  if (normal.norm() == 0) throw Error("a circle's three points must not be collinear");
  const Eigen::Vector3f u = (p1 - centre).normalized(), v = normal.normalized().cross(u);
  std::vector<Eigen::Vector3f> rim;
  for (int i = 0; i < segments; ++i) {
    const float t = kTwoPi * static_cast<float>(i) / static_cast<float>(segments);
    rim.push_back(centre + radius * (std::cos(t) * u + std::sin(t) * v));
  }
  Mesh mesh;
  appendPolygon(mesh, rim);
  return mesh;
}

Mesh box(const Eigen::Vector3f& size) {
  if (!(size.minCoeff() > 0)) throw Error("a box needs positive sizes");
  const float x = size.x() / 2, y = size.y() / 2, z = size.z();
  Mesh m;
  appendPolygon(m, {{-x, -y, 0}, {-x, y, 0}, {x, y, 0}, {x, -y, 0}});  // bottom, facing down
  appendPolygon(m, {{-x, -y, z}, {x, -y, z}, {x, y, z}, {-x, y, z}});
  appendPolygon(m, {{-x, -y, 0}, {x, -y, 0}, {x, -y, z}, {-x, -y, z}});
  appendPolygon(m, {{-x, y, 0}, {-x, y, z}, {x, y, z}, {x, y, 0}});
  appendPolygon(m, {{-x, -y, 0}, {-x, -y, z}, {-x, y, z}, {-x, y, 0}});
  appendPolygon(m, {{x, -y, 0}, {x, y, 0}, {x, y, z}, {x, -y, z}});
  return m;
}

Mesh stairs(int steps, float width, float rise, float run) {
  if (steps < 1 || !(width > 0) || !(rise > 0) || !(run > 0)) throw Error("stairs need steps >= 1 and positive sizes");
  const float y = width / 2, depth = float(steps) * run, top = float(steps) * rise;
  Mesh m;
  appendPolygon(m, {{depth, -y, 0}, {depth, y, 0}, {depth, y, top}, {depth, -y, top}});  // back
  // Per step: the floor strip under it, riser, tread and one column of each side from
  // the floor to the tread. Faces meet edge to edge (no T-junctions), so the edge
  // model finds the same edges on either side of every crease.
  for (int i = 0; i < steps; ++i) {
    const float x0 = float(i) * run, x1 = x0 + run, z0 = float(i) * rise, z1 = z0 + rise;
    appendPolygon(m, {{x0, -y, 0}, {x0, y, 0}, {x1, y, 0}, {x1, -y, 0}});      // floor strip, facing down
    appendPolygon(m, {{x0, -y, z0}, {x0, y, z0}, {x0, y, z1}, {x0, -y, z1}});  // riser, facing -x
    appendPolygon(m, {{x0, -y, z1}, {x0, y, z1}, {x1, y, z1}, {x1, -y, z1}});  // tread
    for (const float side : {-y, y}) {
      // The column's left edge has a vertex at the previous tread's height, where the
      // previous column ends; the fan starts there so no triangle is degenerate.
      std::vector<Eigen::Vector3f> column;
      if (i > 0) column.push_back({x0, side, z0});
      column.insert(column.end(), {{x0, side, 0}, {x1, side, 0}, {x1, side, z1}, {x0, side, z1}});
      if (side > 0) {  // outward on both sides, still starting at the extra vertex
        std::reverse(column.begin(), column.end());
        if (i > 0) std::rotate(column.rbegin(), column.rbegin() + 1, column.rend());
      }
      appendPolygon(m, column);
    }
  }
  return m;
}

void planarUvs(Mesh& mesh, float metres_per_tile, bool distinct_axes) {
  if (!(metres_per_tile > 0)) throw Error("texture scale must be positive");
  // Offsets in tiles, far from each other and from simple fractions.
  const Eigen::Vector2f axis_offset[3] = {
      {0.0f, 0.0f}, distinct_axes ? Eigen::Vector2f(0.37f, 0.61f) : Eigen::Vector2f::Zero(),
      distinct_axes ? Eigen::Vector2f(0.71f, 0.23f) : Eigen::Vector2f::Zero()};
  mesh.uvs.resize(mesh.positions.size());
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const Eigen::Vector3f n = i < mesh.normals.size() ? mesh.normals[i] : Eigen::Vector3f::UnitZ();
    int axis = 0;
    n.cwiseAbs().maxCoeff(&axis);
    const Eigen::Vector3f& p = mesh.positions[i];
    const int a = axis == 0 ? 1 : 0, b = axis == 2 ? 1 : 2;
    mesh.uvs[i] = Eigen::Vector2f(p[a], -p[b]) / metres_per_tile + axis_offset[axis];  // v grows downwards in the image
  }
}

}  // namespace sensable::render
