// Height maps from top-down renders of scenes against the stairs' own geometry.
#include <cmath>
#include <numbers>

#include "engine/core/error.h"
#include "engine/maps/scene_height_map.h"
#include "engine/render/scene.h"
#include "tests/support/gpu_test.h"

using namespace sensable;

namespace {

// The white stairs (3 steps, rise 0.15, run 0.3, 0.8 wide, climbing +x from x = 0),
// shifted by `offset`: the height of a point, or -1 within 1.5 cm of an edge.
double stairsHeight(const Eigen::Vector2d& p, const Eigen::Vector2d& offset) {
  const Eigen::Vector2d q = p - offset;
  constexpr double kEdge = 0.016;  // cell centres lie 5 mm off the edges
  if (std::abs(std::abs(q.y()) - 0.4) < kEdge) return -1;
  if (std::abs(q.y()) > 0.4 || q.x() < -kEdge || q.x() > 0.9 + kEdge) return 0;
  for (int edge = 0; edge <= 3; ++edge)
    if (std::abs(q.x() - 0.3 * edge) < kEdge) return -1;
  return 0.15 * (std::floor(q.x() / 0.3) + 1);
}

}  // namespace

GPU_TEST_CASE("a top-down render of the stairs gives their heights within 5 mm", "[maps][render]") {
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/stairs_white.json");
  maps::SceneHeightOptions options;
  options.min = {-0.5, -0.7}, options.max = {2.0, 0.7};
  options.cell = 0.01;
  const maps::GridMap map = maps::renderHeightMap(test::context(), scene, options);
  const maps::GridGeometry& g = map.geometry();
  REQUIRE(g.cols == 250);
  REQUIRE(g.rows == 140);
  int checked = 0;
  double worst = 0;
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      const double expected = stairsHeight(g.centre({r, c}), {0, 0});
      if (expected < 0) continue;
      worst = std::max(worst, std::abs(map.layer(maps::kHeight)(r, c) - expected));
      ++checked;
    }
  CHECK(checked > 30000);
  CHECK(worst < 0.005);
  CHECK(map.layer(maps::kOccupancy).maxCoeff() == 0.0f);
}

GPU_TEST_CASE("objects move to a future time before the render; keep-out objects mark occupancy", "[maps][render]") {
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/stairs_white.json");
  maps::SceneHeightOptions options;
  options.min = {-1.0, -1.0}, options.max = {2.5, 1.5};
  options.cell = 0.02;
  options.time = 2.0;
  options.motions["stairs"] = {{0.5, 0, 0}, 0};  // 1 m along x by t = 2 s
  options.keepout = {"stairs"};
  options.ignore = {"floor"};
  const maps::GridMap moved = maps::renderHeightMap(test::context(), scene, options);
  CHECK(*moved.at(maps::kHeight, {1.15, 0}) == Approx(0.15).margin(0.005));
  CHECK(*moved.at(maps::kHeight, {1.75, 0.2}) == Approx(0.45).margin(0.005));
  CHECK(*moved.at(maps::kHeight, {0.45, 0}) == 0.0f);
  CHECK(*moved.at(maps::kOccupancy, {1.45, 0}) == 1.0f);
  CHECK(*moved.at(maps::kOccupancy, {0.5, 0}) == 0.0f);

  options.time = 1.0;
  options.motions["stairs"] = {{0, 0, 0}, std::numbers::pi / 2};  // a quarter turn: they climb along +y
  const maps::GridMap turned = maps::renderHeightMap(test::context(), scene, options);
  CHECK(*turned.at(maps::kHeight, {0, 0.15}) == Approx(0.15).margin(0.005));
  CHECK(*turned.at(maps::kHeight, {0.2, 0.75}) == Approx(0.45).margin(0.005));
  CHECK(*turned.at(maps::kHeight, {0.75, 0.2}) == 0.0f);

  options.keepout = {"staircase"};
  CHECK_THROWS_WITH(maps::renderHeightMap(test::context(), scene, options), Catch::Contains("staircase: no such object"));
  options.keepout.clear();
  options.cell = 0;
  CHECK_THROWS_WITH(maps::renderHeightMap(test::context(), scene, options), Catch::Contains("cell: must be positive"));
}
