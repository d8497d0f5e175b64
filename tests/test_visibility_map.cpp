// The floor map of what the head camera would see: thesis costs per torso yaw, the
// occlusion cost and the predicted deviation, on the shaded square and the cupboard.
#include <cmath>

#include "engine/render/scene.h"
#include "engine/visibility/predicted_covariance.h"
#include "engine/visibility/visibility_engine.h"
#include "engine/visibility/visibility_map.h"
#include "support/gpu_test.h"
#include "support/square_scene.h"

using namespace sensable;
using namespace sensable::visibility;

GPU_TEST_CASE("the visibility map costs turning away, looking down and the shade over the square", "[visibility][gpu]") {
  const render::Scene scene = test::squareScene();  // a 1 m square on the floor, a shade 1 m over its x > 0 half
  VisibilityEngine engine(test::context(), scene);
  CovariancePredictor predictor(scene);
  VisibilityMapOptions options;
  options.area = Eigen::AlignedBox2d(Eigen::Vector2d(-3, -1), Eigen::Vector2d(3, 1));
  options.cell = 0.5;
  const maps::GridMap map = visibilityMap(scene, engine, predictor, options);
  const auto at = [&](const std::string& layer, double x, double y) { return *map.at(layer, {x, y}); };
  // 2.75 m to the -x side: the square lies ahead for yaw 0 (x forward), behind for 180.
  CHECK(at(visibilityCostLayer(0), -2.75, 0.25) == 0);
  CHECK(at(visibilityCostLayer(180), -2.75, 0.25) == 10);
  CHECK(at(visibilityCostLayer(90), -2.75, 0.25) > 0);
  // Over the square the head would have to look 80 degrees down, past its 28.
  CHECK(at(visibilityCostLayer(0), 0.25, 0.25) == 10);
  // Far on the -x side the shade hides none of the square; over the shade, all but a sliver.
  CHECK(at(kOcclusionCostLayer, -2.75, 0.25) < 0.02);
  CHECK(at(kOcclusionCostLayer, 0.25, 0.25) > 0.4);
  // Nearer, the square is better fixed.
  const double near = at(kTranslationSdLayer, -1.25, 0.25), far = at(kTranslationSdLayer, -2.75, 0.25);
  CHECK(std::isfinite(near));
  CHECK(near < far);
  CHECK(map.layerNames().size() == 6);
}

GPU_TEST_CASE("the visibility map leaves out cells whose camera would stand inside the cupboard", "[visibility][gpu]") {
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/cupboard.json");
  VisibilityEngine engine(test::context(), scene);
  CovariancePredictor predictor(scene);
  VisibilityMapOptions options;
  options.target = scene.findObject("can");
  options.cell = 0.2;
  options.area = Eigen::AlignedBox2d(Eigen::Vector2d(-0.2, -1), Eigen::Vector2d(2.2, 1));
  const maps::GridMap map = visibilityMap(scene, engine, predictor, options);
  CHECK(std::isnan(*map.at(kOcclusionCostLayer, {1.1, 0.1})));  // inside the cupboard at 1.4 m
  CHECK(std::isnan(*map.at(visibilityCostLayer(0), {1.1, 0.1})));
  CHECK(*map.at(kOcclusionCostLayer, {0.1, 0.1}) < 0.05);  // in front of its open side
  CHECK(*map.at(kOcclusionCostLayer, {2.1, 0.1}) == 1);    // behind its back board
  options.target = 7;
  CHECK_THROWS_WITH(visibilityMap(scene, engine, predictor, options), Catch::Contains("target: no object 7"));
  options.target = 1;
  options.cell = 0;
  CHECK_THROWS_WITH(visibilityMap(scene, engine, predictor, options), Catch::Contains("cell: must be positive"));
}
