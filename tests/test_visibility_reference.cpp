// The visibility engine's CPU side: the BVH against brute force, and the dense
// ray-cast reference against cases whose fractions are known exactly.
#include <catch2/catch.hpp>

#include <random>

#include "bench/visibility_cases.h"
#include "engine/core/error.h"
#include "engine/render/scene.h"
#include "engine/render/shapes.h"
#include "engine/render/edge_model.h"
#include "engine/render/trajectory.h"
#include "engine/visibility/predicted_covariance.h"
#include "engine/visibility/reference.h"
#include "engine/visibility/triangle_bvh.h"
#include "engine/visibility/view_geometry.h"
#include "support/square_scene.h"

using namespace sensable;
using namespace sensable::visibility;
using sensable::test::downQuery;
using sensable::test::lookingDown;


TEST_CASE("The BVH finds the same nearest hit as testing every triangle", "[visibility]") {
  std::mt19937 random(7);
  std::uniform_real_distribution<float> unit(-1, 1);
  std::vector<Eigen::Vector3f> corners;
  for (int t = 0; t < 300; ++t) {
    const Eigen::Vector3f centre(2 * unit(random), 2 * unit(random), 2 * unit(random));
    for (int k = 0; k < 3; ++k) corners.push_back(centre + 0.3f * Eigen::Vector3f(unit(random), unit(random), unit(random)));
  }
  const TriangleBvh bvh(corners);
  REQUIRE(bvh.triangleCount() == 300);
  int hits = 0;
  for (int ray = 0; ray < 2000; ++ray) {
    const Eigen::Vector3f origin(3 * unit(random), 3 * unit(random), 3 * unit(random));
    Eigen::Vector3f direction(unit(random), unit(random), unit(random));
    if (ray % 10 == 0) direction = Eigen::Vector3f(0, 0, 1);  // axis-parallel: zero components
    float brute = TriangleBvh::kNoHit;
    for (int t = 0; t < 300; ++t) {
      const float hit = rayTriangle(origin, direction, corners[3 * t], corners[3 * t + 1], corners[3 * t + 2]);
      if (hit > 0.01f && hit < 50 && hit < brute) brute = hit;
    }
    const float found = bvh.nearestHit(origin, direction, 0.01f, 50);
    CHECK(bvh.anyHit(origin, direction, 0.01f, 50) == (brute != TriangleBvh::kNoHit));
    if (brute == TriangleBvh::kNoHit) {
      CHECK(found == TriangleBvh::kNoHit);
    } else {
      ++hits;
      CHECK(found == Approx(brute).epsilon(1e-6));
    }
  }
  CHECK(hits > 150);  // 193 with this seed: the comparison covers hits, not only misses
  CHECK(TriangleBvh().nearestHit({0, 0, 0}, {0, 0, 1}, 0, 1) == TriangleBvh::kNoHit);
}

TEST_CASE("The visibility reference gives exact fractions for a square seen from above", "[visibility]") {
  const render::Scene scene = test::squareScene();
  ReferenceVisibility reference(scene);
  const VisibilityQuery query = downQuery(0);
  std::vector<Viewpoint> views(4);
  views[0].cam_T_world = lookingDown(2);
  // The target's centre on the image's left border: half of it is outside.
  views[1].cam_T_world = lookingDown(2) * Eigen::Translation3d(1.6, 0, 0);
  // Behind the camera: looking up from below the floor.
  views[2].cam_T_world = lookingDown(-2);
  views[3].cam_T_world = lookingDown(2);
  render::Model slab_model;
  slab_model.meshes.push_back(render::box({0.1f, 2.0f, 0.001f}));
  slab_model.nodes.push_back(render::Node{"slab", -1, Eigen::Affine3f::Identity(), {0}, {}});
  const int slab = reference.addExtraModel(slab_model);
  views[3].extra.push_back({slab, Eigen::Isometry3d(Eigen::Translation3d(-0.15, 0, 1))});  // over x in [-0.2, -0.1]
  const std::vector<ViewVisibility> result = reference.evaluate(query, views);
  REQUIRE(result.size() == 4);
  // 1 m at 2 m with f = 100 px: a 50 x 50 px square; the shade covers its x > 0 half.
  CHECK(result[0].target_pixels == Approx(2500).epsilon(0.002));
  CHECK(result[0].in_image == Approx(1));
  CHECK(result[0].unoccluded == Approx(0.5).margin(0.005));
  CHECK(result[1].in_image == Approx(0.5).margin(0.005));
  CHECK(result[1].target_pixels == Approx(1250).epsilon(0.005));
  CHECK(result[2].target_pixels == 0);
  CHECK(result[2].in_image == 0);
  CHECK(result[2].unoccluded == 0);
  CHECK_FALSE(result[2].visible());
  // The slab, halfway up, hides x in [-0.4, -0.2] of the target as well as the shade's half.
  CHECK(result[3].unoccluded == Approx(0.3).margin(0.005));
  // At half the resolution, the same fractions and a quarter of the pixels.
  VisibilityQuery half = query;
  half.width = 80;
  half.height = 60;
  const ViewVisibility coarse = reference.evaluate(half, std::span(views).first(1))[0];
  CHECK(coarse.target_pixels == Approx(625).epsilon(0.005));
  CHECK(coarse.unoccluded == Approx(0.5).margin(0.005));
}

TEST_CASE("Visibility queries refuse what they cannot answer, naming the field", "[visibility]") {
  const render::Scene scene = test::squareScene();
  ReferenceVisibility reference(scene);
  std::vector<Viewpoint> views(1);
  views[0].cam_T_world = lookingDown(2);
  VisibilityQuery query = downQuery(0);
  CHECK_THROWS_WITH(reference.evaluate(query, {}), Catch::Contains("viewpoints: the batch is empty"));
  query.target = 2;
  CHECK_THROWS_WITH(reference.evaluate(query, views), Catch::Contains("target: 2 is not an object of the scene (it has 2)"));
  query = downQuery(0);
  query.camera.fx = 0;
  CHECK_THROWS_WITH(reference.evaluate(query, views), Catch::Contains("camera.intrinsics"));
  query = downQuery(0);
  query.width = 0;
  CHECK_THROWS_WITH(reference.evaluate(query, views), Catch::Contains("resolution: 0x120"));
  query = downQuery(0);
  query.near_plane = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(reference.evaluate(query, views), Catch::Contains("near_plane/far_plane"));
  query = downQuery(0);
  views[0].extra.push_back({3, Eigen::Isometry3d::Identity()});
  CHECK_THROWS_WITH(reference.evaluate(query, views), Catch::Contains("extra.model: 3 was not added"));
}

TEST_CASE("Closed surfaces are told from open ones by their edges, and their outside by their volume", "[visibility]") {
  const auto corners = [](const render::Mesh& mesh) {
    render::Model model;
    model.meshes.push_back(mesh);
    model.nodes.push_back(render::Node{"part", -1, Eigen::Affine3f::Identity(), {0}, {}});
    return model.trianglePositions();
  };
  const std::vector<Eigen::Vector3f> box = corners(render::box({1, 2, 3}));
  const std::vector<signed char> outward = outwardWinding(box);
  REQUIRE(outward.size() == 12);
  CHECK(std::count(outward.begin(), outward.end(), 1) == 12);  // the shapes wind counter-clockwise from outside
  // Every face wound the other way: closed still, and each triangle knows it.
  std::vector<Eigen::Vector3f> inside_out = box;
  for (std::size_t t = 0; t < inside_out.size(); t += 3) std::swap(inside_out[t + 1], inside_out[t + 2]);
  const std::vector<signed char> inward = outwardWinding(inside_out);
  REQUIRE(inward.size() == 12);
  CHECK(std::count(inward.begin(), inward.end(), -1) == 12);
  // Two boxes, one of them inside out: each part has its own outside.
  std::vector<Eigen::Vector3f> both = box;
  for (const Eigen::Vector3f& p : inside_out) both.push_back(p + Eigen::Vector3f(5, 0, 0));
  const std::vector<signed char> mixed = outwardWinding(both);
  REQUIRE(mixed.size() == 24);
  CHECK(std::count(mixed.begin(), mixed.begin() + 12, 1) == 12);
  CHECK(std::count(mixed.begin() + 12, mixed.end(), -1) == 12);
  std::vector<Eigen::Vector3f> open = box;
  open.resize(open.size() - 3);  // one triangle less
  CHECK(outwardWinding(open).empty());
  std::vector<Eigen::Vector3f> flipped = box;
  std::swap(flipped[1], flipped[2]);  // one triangle wound the wrong way
  CHECK(outwardWinding(flipped).empty());
  // The stairs' side faces meet the treads in T-junctions: open to this test, so
  // their back faces are kept (slower, never wrong).
  CHECK(outwardWinding(corners(render::stairs(3, 0.8f, 0.15f, 0.3f))).empty());
  CHECK(outwardWinding(objectCorners(test::squareScene())[0]).empty());  // a plane
  // The can of the cupboard scene (a side and two caps) and the cupboard's boards.
  const render::Scene cupboard = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/cupboard.json");
  CHECK_FALSE(outwardWinding(objectCorners(cupboard)[std::size_t(cupboard.findObject("can"))]).empty());
  CHECK_FALSE(outwardWinding(objectCorners(cupboard)[std::size_t(cupboard.findObject("cupboard"))]).empty());
}

TEST_CASE("Predicted covariance: hidden edges are left out, and distance and occlusion raise the deviations", "[visibility]") {
  render::Model cube;
  cube.meshes.push_back(render::box({0.2f, 0.2f, 0.2f}));
  cube.nodes.push_back(render::Node{"cube", -1, Eigen::Affine3f::Identity(), {0}, {}});
  const render::EdgeModel edges = render::EdgeModel::build(cube);
  const Eigen::Isometry3d world_T_cube = Eigen::Isometry3d::Identity();
  const TriangleBvh alone(placedCorners(cube, world_T_cube));
  const geometry::CameraModel camera = bench::visibilityCamera();
  const auto from = [](const Eigen::Vector3d& eye) { return render::lookAt(eye, {0, 0, 0.1}).inverse(); };
  const Eigen::Vector3d oblique(0.6, -0.45, 0.5);
  const PredictedCovariance near_view = predictCovariance(camera, edges, from(oblique), world_T_cube, alone);
  const PredictedCovariance through = predictCovariance(camera, edges, from(oblique), world_T_cube, TriangleBvh());
  // Three faces show nine edges; with no surfaces to hide them all twelve get nodes.
  CHECK(near_view.visible_nodes > 20);
  CHECK(near_view.visible_nodes < through.visible_nodes);
  CHECK(double(near_view.visible_nodes) / through.visible_nodes == Approx(9.0 / 12).margin(0.08));
  REQUIRE(std::isfinite(near_view.translation_sd));
  REQUIRE(std::isfinite(near_view.rotation_sd));
  // Twice as far: fewer nodes, each constraining less, so both deviations grow.
  const PredictedCovariance far_view = predictCovariance(camera, edges, from(2.0 * oblique), world_T_cube, alone);
  CHECK(far_view.visible_nodes < near_view.visible_nodes);
  CHECK(far_view.translation_sd > 2 * near_view.translation_sd);
  CHECK(far_view.rotation_sd > near_view.rotation_sd);
  CHECK(far_view.log_det_information < near_view.log_det_information);
  // A board in front of half the cube hides nodes and loosens the fit.
  render::Model board;
  board.meshes.push_back(render::box({0.02f, 1.0f, 1.0f}));
  board.nodes.push_back(render::Node{"board", -1, Eigen::Affine3f::Identity(), {0}, {}});
  std::vector<Eigen::Vector3f> with_board = placedCorners(cube, world_T_cube);
  const std::vector<Eigen::Vector3f> board_corners = placedCorners(board, Eigen::Isometry3d(Eigen::Translation3d(0.3, 0.275, -0.3)));
  with_board.insert(with_board.end(), board_corners.begin(), board_corners.end());
  const PredictedCovariance hidden = predictCovariance(camera, edges, from(oblique), world_T_cube, TriangleBvh(with_board));
  INFO("nodes: " << near_view.visible_nodes << " in the open, " << hidden.visible_nodes << " behind the board");
  CHECK(hidden.visible_nodes < 0.8 * near_view.visible_nodes);
  CHECK(hidden.visible_nodes > 0.2 * near_view.visible_nodes);
  CHECK(hidden.translation_sd > near_view.translation_sd);
  // Behind the camera: no node, nothing constrained.
  const PredictedCovariance behind = predictCovariance(camera, edges, render::lookAt(oblique, 2.0 * oblique).inverse(), world_T_cube, alone);
  CHECK(behind.visible_nodes == 0);
  CHECK(std::isinf(behind.translation_sd));
  CHECK(std::isinf(behind.log_det_information));
}
