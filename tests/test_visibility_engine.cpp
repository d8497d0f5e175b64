// The GPU visibility engine against the dense CPU reference (one ray per sample at
// four times the query's resolution), on the stairs, the cupboard and the table.
#include <algorithm>
#include <cstdio>

#include "bench/visibility_cases.h"
#include "engine/core/error.h"
#include "engine/render/scene.h"
#include "engine/visibility/reference.h"
#include "engine/visibility/visibility_engine.h"
#include "support/gpu_test.h"
#include "support/square_scene.h"

using namespace sensable;
using namespace sensable::visibility;

namespace {

// The largest absolute differences, over the candidates whose target shows at least 1 %
// of the image (a target the tracker could follow) and over those that show less.
struct Agreement {
  double unoccluded = 0, in_image = 0;
  double small_unoccluded = 0, small_in_image = 0;
  int visible = 0, small = 0, partly_hidden = 0, partly_outside = 0;
};

Agreement compare(const std::string& scene_file, const std::string& target_name, int count) {
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/" + scene_file);
  const int target = scene.findObject(target_name);
  REQUIRE(target >= 0);
  VisibilityEngine engine(test::context(), scene);
  ReferenceVisibility reference(scene);
  bench::ViewpointCases cases;
  cases.arm_model = engine.addExtraModel(bench::armModel());
  REQUIRE(reference.addExtraModel(bench::armModel()) == cases.arm_model);
  const std::vector<Viewpoint> views = bench::randomViewpoints(scene, target, count, cases);
  VisibilityQuery query;
  query.camera = bench::visibilityCamera();
  query.target = target;
  const std::vector<ViewVisibility> gpu = engine.evaluate(query, views);
  std::vector<ViewVisibility> cpu = reference.evaluate(query, views);  // 4 samples per pixel side
  // Four samples per pixel side leave a target of a few hundred pixels with a coarse
  // reference of its own (an edge along a row of samples moves its count by half a
  // row): smaller targets are sampled at 8 or 16 per side, for 16,000 samples or more.
  auto side = [](double pixels) { return pixels >= 1000 ? 4 : pixels >= 250 ? 8 : 16; };
  for (const int s : {8, 16}) {
    std::vector<Viewpoint> finer;
    std::vector<std::size_t> index;
    for (std::size_t i = 0; i < views.size(); ++i)
      if (side(cpu[i].target_pixels) == s) finer.push_back(views[i]), index.push_back(i);
    if (finer.empty()) continue;
    const std::vector<ViewVisibility> fine = reference.evaluate(query, finer, s);
    for (std::size_t k = 0; k < finer.size(); ++k) cpu[index[k]] = fine[k];
  }
  Agreement a;
  for (std::size_t i = 0; i < views.size(); ++i) {
    // Either both see the target or neither does; one of under a pixel may be missed
    // by one sampling and met by the other.
    if (cpu[i].target_pixels >= 1) CHECK(gpu[i].target_pixels > 0);
    if (gpu[i].target_pixels == 0 || cpu[i].target_pixels < 1) continue;
    const double unoccluded = std::abs(gpu[i].unoccluded - cpu[i].unoccluded), in_image = std::abs(gpu[i].in_image - cpu[i].in_image);
    if (cpu[i].target_pixels < 0.01 * query.width * query.height) {
      ++a.small;
      a.small_unoccluded = std::max(a.small_unoccluded, unoccluded);
      a.small_in_image = std::max(a.small_in_image, in_image);
      continue;
    }
    a.unoccluded = std::max(a.unoccluded, unoccluded);
    a.in_image = std::max(a.in_image, in_image);
    ++a.visible;
    a.partly_hidden += cpu[i].unoccluded < 0.95;
    a.partly_outside += cpu[i].in_image < 0.95;
  }
  std::printf("visibility %-18s %4d candidates, %d showing 1 %% of the image or more (%d partly hidden, %d partly outside): "
              "max |GPU - CPU| unoccluded %.4f, in image %.4f; %d smaller: %.4f, %.4f\n",
              scene_file.c_str(), count, a.visible, a.partly_hidden, a.partly_outside, a.unoccluded, a.in_image, a.small,
              a.small_unoccluded, a.small_in_image);
  return a;
}

}  // namespace

GPU_TEST_CASE("GPU visibility agrees with the dense ray-cast reference on stairs, cupboard and table", "[visibility][gpu]") {
  for (const auto& [file, target] : {std::pair{"stairs_brick.json", "stairs"}, {"cupboard.json", "can"}, {"table_top.json", "cube"}}) {
    const Agreement a = compare(file, target, 1000);
    CHECK(a.unoccluded <= 0.01);
    CHECK(a.in_image <= 0.01);
    CHECK(a.small_unoccluded <= 0.01);  // the issue's bound holds for every candidate, slivers of a few pixels included
    CHECK(a.small_in_image <= 0.01);
    // The cases must exercise both fractions, or agreement would prove little.
    CHECK(a.visible > 300);
    CHECK(a.partly_hidden > 50);
    CHECK(a.partly_outside > 50);
  }
}

GPU_TEST_CASE("GPU visibility of a square from above agrees with the reference, near and far", "[visibility][gpu]") {
  const render::Scene scene = test::squareScene();
  VisibilityEngine engine(test::context(), scene);
  ReferenceVisibility reference(scene);
  const VisibilityQuery query = test::downQuery(0);
  std::vector<Viewpoint> views(5);
  views[0].cam_T_world = test::lookingDown(2);  // half shaded
  views[1].cam_T_world = test::lookingDown(2) * Eigen::Translation3d(1.6, 0, 0);  // half outside
  views[2].cam_T_world = test::lookingDown(-2);  // behind the camera
  views[3].cam_T_world = test::lookingDown(2);
  REQUIRE(engine.addExtraModel(bench::armModel()) == reference.addExtraModel(bench::armModel()));
  views[3].extra.push_back({0, Eigen::Isometry3d(Eigen::Translation3d(-0.2, 0, 1))});  // the arm upright over the left half
  // The grid follows the target's size: 20 m up, a 5 x 5 px target, the same fractions.
  views[4].cam_T_world = test::lookingDown(20);
  const std::vector<ViewVisibility> gpu = engine.evaluate(query, views);
  const std::vector<ViewVisibility> cpu = reference.evaluate(query, views, 16);
  for (std::size_t i = 0; i < views.size(); ++i) {
    INFO("view " << i);
    CHECK(gpu[i].unoccluded == Approx(cpu[i].unoccluded).margin(0.01));
    CHECK(gpu[i].in_image == Approx(cpu[i].in_image).margin(0.01));
    CHECK(gpu[i].target_pixels == Approx(cpu[i].target_pixels).epsilon(0.02));
  }
  CHECK(gpu[0].unoccluded == Approx(0.5).margin(0.01));
  CHECK(gpu[1].in_image == Approx(0.5).margin(0.01));
  CHECK(gpu[2].target_pixels == 0);
  CHECK(gpu[3].unoccluded < gpu[0].unoccluded - 0.02);
  CHECK(gpu[4].target_pixels == Approx(25).epsilon(0.02));
  VisibilityEngineConfig bad;
  bad.samples = 0;
  CHECK_THROWS_WITH(VisibilityEngine(test::context(), scene, bad), Catch::Contains("samples: expected 64 to"));
  CHECK_THROWS_WITH(engine.evaluate(query, {}), Catch::Contains("viewpoints: the batch is empty"));
  views[0].extra.push_back({5, Eigen::Isometry3d::Identity()});
  CHECK_THROWS_WITH(engine.evaluate(query, views), Catch::Contains("extra.model: 5 was not added"));
}

GPU_TEST_CASE("a surface the target lies on does not hide it, for the engine or the reference", "[visibility][gpu]") {
  // A square decal on a floor in its own plane: rounding alone would pick a winner
  // sample by sample, so a contact must count as seen.
  const render::Scene scene = render::parseScene(R"({"objects": [
    {"name": "decal", "shape": {"type": "plane", "size": [1, 1]}, "pose": {"translation": [0.1, 0.05, 0], "rotation_deg": [0, 0, 17]}},
    {"name": "floor", "shape": {"type": "plane", "size": [4, 4]}}]})",
                                                 "decal.json", ".");
  VisibilityEngine engine(test::context(), scene);
  ReferenceVisibility reference(scene);
  std::vector<Viewpoint> views(2);
  views[0].cam_T_world = test::lookingDown(2);
  views[1].cam_T_world = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()) * test::lookingDown(2.5);  // oblique
  const VisibilityQuery query = test::downQuery(0);
  const std::vector<ViewVisibility> gpu = engine.evaluate(query, views);
  const std::vector<ViewVisibility> cpu = reference.evaluate(query, views, 4);
  for (std::size_t i = 0; i < views.size(); ++i) {
    INFO("view " << i);
    REQUIRE(cpu[i].target_pixels > 1000);
    CHECK(gpu[i].unoccluded == 1.0);
    CHECK(cpu[i].unoccluded == 1.0);
  }
}

GPU_TEST_CASE("a batch staged on several cores answers as one staged on one", "[visibility][gpu]") {
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/cupboard.json");
  const int target = scene.findObject("can");
  VisibilityEngine engine(test::context(), scene);
  bench::ViewpointCases cases;
  cases.arm_model = engine.addExtraModel(bench::armModel());
  const std::vector<Viewpoint> views = bench::randomViewpoints(scene, target, 256, cases);
  VisibilityQuery query;
  query.camera = bench::visibilityCamera();
  query.target = target;
  // 64 candidates are staged on one core, 256 in runs of them on every core; a
  // candidate's samples depend on its place in the batch only.
  const std::vector<ViewVisibility> alone = engine.evaluate(query, std::span(views).first(64));
  const std::vector<ViewVisibility> together = engine.evaluate(query, views);
  int seen = 0;
  for (std::size_t i = 0; i < alone.size(); ++i) {
    INFO("candidate " << i);
    CHECK(alone[i].unoccluded == together[i].unoccluded);
    CHECK(alone[i].in_image == together[i].in_image);
    CHECK(alone[i].target_pixels == together[i].target_pixels);
    seen += alone[i].target_pixels > 0;
  }
  CHECK(seen > 40);
}
