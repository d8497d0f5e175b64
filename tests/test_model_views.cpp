// Model views for initialisation: poses spread over the view-sphere band and looking
// at the model, renders whose depth lifts pixels back onto the model's surface.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/core/error.h"
#include "engine/init/model_views.h"
#include "engine/render/scene.h"
#include "tests/support/gpu_test.h"

using namespace sensable;

namespace {

const geometry::CameraModel kCamera{320, 240, 300, 300, 159.5, 119.5, {}};

render::Model boxModel() {
  return render::parseScene(R"({"objects": [{"name": "box", "shape": {"type": "box", "size": [0.2, 0.12, 0.08]}}]})", "box.json", ".")
      .models[0];
}

}  // namespace

TEST_CASE("view poses spread over the sphere band, look at the model and frame it", "[init]") {
  const render::Model box = boxModel();
  init::ViewSphere sphere;
  sphere.views = 10;
  const auto poses = init::viewPoses(box.bounds(), kCamera, sphere);
  REQUIRE(poses.size() == 10);
  const Eigen::Vector3d centre = (0.5 * (box.bounds().min + box.bounds().max)).cast<double>();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector3d c = poses[i] * centre;
    CHECK(c.z() > 0);
    CHECK(std::abs(kCamera.fx * c.x() / c.z()) < 1e-6);  // the centre on the optical axis
    CHECK(std::abs(kCamera.fy * c.y() / c.z()) < 1e-6);
    const Eigen::Vector3d eye = poses[i].inverse().translation() - centre;
    const double elevation = std::asin(eye.z() / eye.norm()) * 180 / M_PI;
    CHECK(elevation >= sphere.min_elevation_deg - 1e-9);
    CHECK(elevation <= sphere.max_elevation_deg + 1e-9);
    for (std::size_t j = 0; j < i; ++j)  // the cameras stand apart
      CHECK((poses[j].inverse().translation() - poses[i].inverse().translation()).norm() > 0.05);
  }
  sphere.min_elevation_deg = 70;
  CHECK_THROWS_AS(init::viewPoses(box.bounds(), kCamera, sphere), InputError);
}

GPU_TEST_CASE("rendered model views lift their pixels back onto the model", "[init][gpu]") {
  const render::Model box = boxModel();
  init::ViewSphere sphere;
  sphere.views = 3;
  const auto views = init::renderModelViews(test::context(), box, kCamera, sphere);
  REQUIRE(views.size() == 3);
  for (const init::ModelView& v : views) {
    int on_model = 0;
    for (int row = 4; row < v.height; row += 9)
      for (int col = 4; col < v.width; col += 9) {
        const Eigen::Vector3d p = init::liftToModel(v, kCamera, Eigen::Vector2f(float(col), float(row)));
        if (std::isnan(p.x())) continue;
        ++on_model;
        // On the box's surface: inside its bounds, and within a few millimetres of a face...
        const Eigen::Vector3d lo = box.bounds().min.cast<double>(), hi = box.bounds().max.cast<double>();
        double to_face = 1;
        for (int a = 0; a < 3; ++a) to_face = std::min({to_face, std::abs(p[a] - lo[a]), std::abs(p[a] - hi[a])});
        CHECK(to_face < 0.003);
        CHECK((lo - p).maxCoeff() < 0.003);
        CHECK((p - hi).maxCoeff() < 0.003);
        // ...and seen at the pixel it came from.
        const Eigen::Vector3d c = v.cam_T_obj * p;
        CHECK(std::hypot(kCamera.fx * c.x() / c.z() + kCamera.cx - col, kCamera.fy * c.y() / c.z() + kCamera.cy - row) < 0.01);
      }
    CHECK(on_model > 50);  // of 900 samples: the box fills a part of its bounding sphere
    CHECK(std::isnan(init::liftToModel(v, kCamera, Eigen::Vector2f(1, 1)).x()));  // a corner shows the background
  }
}
