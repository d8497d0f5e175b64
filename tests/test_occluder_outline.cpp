// Known occluders' outlines: the hull of a box's projection, cut at the near plane, and
// the test that drops control nodes whose edge search would cross it in front of them.
#include <catch2/catch.hpp>

#include "engine/track/control_nodes.h"
#include "engine/track/occluder_outline.h"

using namespace sensable;
using namespace sensable::track;

namespace {

geometry::CameraModel camera() { return {640, 480, 500, 500, 320, 240, {}}; }

// A 0.2 m cube centred on the optical axis, `depth` ahead.
Eigen::Isometry3d ahead(double depth) { return Eigen::Isometry3d(Eigen::Translation3d(0, 0, depth)); }
const Eigen::AlignedBox3d kCube(Eigen::Vector3d(-0.1, -0.1, -0.1), Eigen::Vector3d(0.1, 0.1, 0.1));

ControlNode nodeAt(double u, double v, Eigen::Vector2d normal, double depth) {
  ControlNode n;
  n.point = n.direction = Eigen::Vector3d::Zero();
  n.pixel = {u, v};
  n.normal = normal.normalized();
  n.depth = depth;
  return n;
}

}  // namespace

TEST_CASE("a box's outline is the hull of its projected corners, with their depths", "[track]") {
  const auto outline = boxOutline(camera(), kCube, ahead(1.0), 0.01);
  REQUIRE(outline);
  // The near face (z = 0.9) projects to +-55.6 px, the far face inside it: the hull is the near face.
  REQUIRE(outline->hull.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(std::abs(outline->hull[i].x() - 320) == Approx(500 * 0.1 / 0.9));
    CHECK(outline->depth[i] == Approx(0.9));
  }
  CHECK_FALSE(boxOutline(camera(), kCube, ahead(-1.0), 0.01));  // wholly behind the camera
}

TEST_CASE("a box cut by the near plane keeps the part beyond it", "[track]") {
  const auto outline = boxOutline(camera(), kCube, ahead(0.05), 0.01);  // its front half is behind the camera
  REQUIRE(outline);
  for (const double d : outline->depth) CHECK(d >= 0.01 - 1e-12);
  // The cut face at z = 0.01 projects to +-5000 px.
  double widest = 0;
  for (const Eigen::Vector2d& h : outline->hull) widest = std::max(widest, std::abs(h.x() - 320));
  CHECK(widest == Approx(5000));
}

TEST_CASE("nodes whose search crosses an occluder's outline in front of them are dropped", "[track]") {
  const auto outline = boxOutline(camera(), kCube, ahead(1.0), 0.01);
  REQUIRE(outline);
  const double edge = 320 + 500 * 0.1 / 0.9;  // the outline's right side, u = 375.6
  std::vector<ControlNode> nodes{
      nodeAt(edge + 10, 240, {1, 0}, 2.0),  // behind the box, its search crosses the side: dropped
      nodeAt(edge + 10, 240, {0, 1}, 2.0),  // searching along the side, not across it: kept
      nodeAt(edge + 30, 240, {1, 0}, 2.0),  // 30 px off, out of a 15 px search: kept
      nodeAt(edge + 10, 240, {1, 0}, 0.5),  // in front of the box: its outline is behind, kept
  };
  dropNodesNearOutlines(std::span(&*outline, 1), 15, nodes);
  REQUIRE(nodes.size() == 3);
  CHECK(nodes[0].normal.y() == Approx(1));
  CHECK(nodes[1].pixel.x() == Approx(edge + 30));
  CHECK(nodes[2].depth == Approx(0.5));
}
