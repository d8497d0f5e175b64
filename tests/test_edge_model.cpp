// The edge model (thesis §6.6): creases, boundaries, segments, short-edge removal and
// silhouettes of curved surfaces.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/render/edge_model.h"
#include "engine/render/model_loaders.h"
#include "engine/render/shapes.h"
#include "tests/support/files.h"

using namespace sensable;
using render::EdgeKind;

namespace {

render::Model modelOf(std::vector<render::Mesh> meshes) {
  render::Model m;
  render::Node root;
  root.name = "root";
  for (auto& mesh : meshes) {
    root.meshes.push_back(int(m.meshes.size()));
    m.meshes.push_back(std::move(mesh));
  }
  m.nodes.push_back(root);
  return m;
}

// A unit cube whose faces are 2x2 grids of quads, so every cube edge is stored as two
// collinear halves.
render::Mesh subdividedCube() {
  render::Mesh mesh;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
          std::vector<Eigen::Vector3f> quad;
          for (const auto& [u, v] : {std::pair{0, 0}, std::pair{1, 0}, std::pair{1, 1}, std::pair{0, 1}}) {
            Eigen::Vector3f p;
            p[axis] = float(side);
            const float a = 0.5f * float(i + u), b = 0.5f * float(j + v);
            p[(axis + 1) % 3] = side ? a : b;  // counter-clockwise from outside on both sides
            p[(axis + 2) % 3] = side ? b : a;
            quad.push_back(p);
          }
          render::appendPolygon(mesh, quad);
        }
  return mesh;
}

std::size_t countKind(const std::vector<render::ModelEdge>& edges, EdgeKind kind) {
  return std::size_t(std::count_if(edges.begin(), edges.end(), [kind](const auto& e) { return e.kind == kind; }));
}

Eigen::Isometry3d cameraLookingAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(std::abs(z.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d obj_T_cam = Eigen::Isometry3d::Identity();
  obj_T_cam.linear().col(0) = x;
  obj_T_cam.linear().col(1) = y;
  obj_T_cam.linear().col(2) = z;
  obj_T_cam.translation() = eye;
  return obj_T_cam.inverse();
}

}  // namespace

TEST_CASE("a cube gives exactly its twelve edges", "[edges]") {
  const auto cao = render::EdgeModel::build(render::loadModel(test::vispModel("cube.cao")));
  CHECK(cao.edges().size() == 12);
  CHECK(countKind(cao.edges(), EdgeKind::Crease) == 12);
  for (const auto& e : cao.edges()) CHECK(std::abs(e.length() - 0.084f) < 1e-6f);
  for (const auto& e : cao.edges()) CHECK(e.face_normals.size() == 2);
  // Split faces: each cube edge arrives as two collinear halves and is joined again.
  const auto split = render::EdgeModel::build(modelOf({subdividedCube()}));
  CHECK(split.edges().size() == 12);
  for (const auto& e : split.edges()) CHECK(std::abs(e.length() - 1.0f) < 1e-6f);
  // A cube has no curved surface, hence no silhouette of its own.
  CHECK(split.silhouettes(cameraLookingAt({3, 2, 1}, {0.5, 0.5, 0.5})).empty());
}

TEST_CASE("a tessellated cylinder gives its rims and two silhouette lines, not its facets", "[edges]") {
  const float radius = 0.05f, height = 0.2f;
  const int segments = 32;
  for (const bool capped : {false, true}) {
    INFO((capped ? "capped" : "open"));
    std::vector<render::Mesh> meshes{render::cylinderSide({0, 0, 0}, {0, 0, height}, radius, segments)};
    if (capped) {  // discs facing out of each end
      meshes.push_back(render::disc({0, 0, 0}, {0, 1, 0}, {1, 0, 0}, radius, segments));
      meshes.push_back(render::disc({0, 0, height}, {1, 0, height}, {0, 1, height}, radius, segments));
    }
    const auto model = render::EdgeModel::build(modelOf(std::move(meshes)));
    // Rims: one edge per facet on each end, at the ends only.
    CHECK(model.edges().size() == std::size_t(2 * segments));
    CHECK(countKind(model.edges(), capped ? EdgeKind::Crease : EdgeKind::Boundary) == std::size_t(2 * segments));
    for (const auto& e : model.edges()) {
      CHECK(std::abs(e.a.z() - e.b.z()) < 1e-6f);
      CHECK((std::abs(e.a.z()) < 1e-6f || std::abs(e.a.z() - height) < 1e-6f));
    }
    // Seen from (1, 0, 0.1): the tangent lines at +-acos(r / 1) around the axis.
    const auto silhouettes = model.silhouettes(cameraLookingAt({1, 0, 0.1}, {0, 0, 0.1}));
    REQUIRE(silhouettes.size() == 2);
    const double expected = std::acos(radius / 1.0), facet = 2 * M_PI / segments;
    for (const auto& s : silhouettes) {
      CHECK(std::abs(std::abs(s.a.z() - s.b.z()) - height) < 1e-6f);  // along the axis, end to end
      const double angle = std::abs(std::atan2(double(s.a.y()), double(s.a.x())));
      CHECK(std::abs(angle - expected) <= facet);
    }
    CHECK(silhouettes[0].a.y() * silhouettes[1].a.y() < 0);  // one on each side
  }
}

TEST_CASE("edges far shorter than the rest are dropped; the crease angle is an option", "[edges]") {
  // A flat 40-gon with one extra vertex 1 mm beside a corner: 41 boundary edges, one tiny.
  std::vector<Eigen::Vector3f> polygon;
  for (int i = 0; i < 40; ++i) {
    const float t = float(2 * M_PI * i / 40);
    polygon.emplace_back(std::cos(t), std::sin(t), 0.f);
    if (i == 0) polygon.emplace_back(1.0f, 0.001f, 0.f);
  }
  render::Mesh flat;
  render::appendPolygon(flat, polygon);
  const auto model = render::EdgeModel::build(modelOf({flat}));
  CHECK(model.edges().size() == 40);
  for (const auto& e : model.edges()) CHECK(e.length() > 0.1f);

  // Two quads meeting at 15 degrees: no crease at the default 20, a crease at 10.
  render::Mesh roof;
  const float dz = float(std::tan(15 * M_PI / 180));
  render::appendPolygon(roof, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  render::appendPolygon(roof, {{1, 0, 0}, {2, 0, dz}, {2, 1, dz}, {1, 1, 0}});
  const render::Model roof_model = modelOf({roof});
  CHECK(countKind(render::EdgeModel::build(roof_model).edges(), EdgeKind::Crease) == 0);
  render::EdgeModelOptions sharp;
  sharp.crease_angle_deg = 10;
  CHECK(countKind(render::EdgeModel::build(roof_model, sharp).edges(), EdgeKind::Crease) == 1);
}

TEST_CASE("explicit .cao lines become segments and replace the face edges they lie on", "[edges]") {
  const std::string path = test::writeFile("cube_with_lines.cao", R"(V1
9
0 0 0
1 0 0
1 1 0
0 1 0
0 0 1
1 0 1
1 1 1
0 1 1
0.5 0.5 2
2
0 1 name=front
4 8
0
6
4 0 3 2 1
4 4 5 6 7
4 0 1 5 4
4 1 2 6 5
4 2 3 7 6
4 3 0 4 7
)");
  const auto model = render::EdgeModel::build(render::loadModel(path));
  CHECK(model.edges().size() == 13);  // 11 creases, the front edge as a segment, the antenna
  CHECK(countKind(model.edges(), EdgeKind::Segment) == 2);
  CHECK(countKind(model.edges(), EdgeKind::Crease) == 11);
}
