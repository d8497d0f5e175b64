// Raster passes: geometry against analytic projection and ray casting, object ids,
// top-down heights and textured colour.
#include <opencv2/core.hpp>

#include <cmath>
#include <cstring>
#include <random>

#include "engine/geometry/projection.h"
#include "engine/render/model_loaders.h"
#include "engine/render/renderer.h"
#include "engine/render/shapes.h"
#include "tests/support/files.h"
#include "tests/support/gpu_test.h"

using namespace sensable;

namespace {

// An axis-aligned box [0, size] as a model (six flat quads, outward).
render::Model boxModel(const Eigen::Vector3f& size) {
  render::Mesh mesh;
  const Eigen::Vector3f s = size;
  auto quad = [&](Eigen::Vector3f a, Eigen::Vector3f b, Eigen::Vector3f c, Eigen::Vector3f d) {
    render::appendPolygon(mesh, {a.cwiseProduct(s), b.cwiseProduct(s), c.cwiseProduct(s), d.cwiseProduct(s)});
  };
  quad({0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0});
  quad({0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1});
  quad({0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1});
  quad({0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0});
  quad({0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0});
  quad({1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1});
  render::Model m;
  m.meshes.push_back(mesh);
  render::Node root;
  root.name = "box";
  root.meshes.push_back(0);
  m.nodes.push_back(root);
  return m;
}

Eigen::Isometry3d pose(double rx, double ry, double rz, Eigen::Vector3d t) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = (Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  p.translation() = t;
  return p;
}

// Ray (origin o, direction d) against the box [0, size]: the entry distance, or -1.
double rayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& size) {
  double t0 = -1e30, t1 = 1e30;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (o[i] < 0 || o[i] > size[i]) return -1;
      continue;
    }
    double a = (0 - o[i]) / d[i], b = (size[i] - o[i]) / d[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a), t1 = std::min(t1, b);
  }
  return t0 <= t1 && t0 > 0 ? t0 : -1;
}

double distanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

const geometry::CameraModel kCamera{640, 480, 600, 600, 319.5, 239.5, {}};

}  // namespace

GPU_TEST_CASE("unprojected rendered depth lies on the surface to within 1 mm at 1 m", "[render]") {
  render::Renderer renderer(test::context(), {640, 480, render::kRenderDepth});
  const Eigen::Vector3d size(0.3, 0.2, 0.25);
  const int box = renderer.addModel(boxModel(size.cast<float>()));
  render::PerspectiveView view{kCamera, Eigen::Isometry3d::Identity(), 0.05, 20};
  const Eigen::Isometry3d world_T_box = pose(0.4, -0.5, 0.3, {-0.12, -0.1, 1.0});
  const auto result = renderer.render(view, {{box, world_T_box, 1}});
  const Eigen::Isometry3d box_T_cam = world_T_box.inverse();
  int hits = 0;
  double worst = 0;
  for (int row = 0; row < 480; row += 7)
    for (int col = 0; col < 640; col += 7) {
      const Eigen::Vector3d ray = box_T_cam.linear() * geometry::unprojectPinhole(kCamera, {double(col), double(row)}, 1.0);
      const double t = rayBox(box_T_cam.translation(), ray, size);
      const Eigen::Vector3d got = render::unprojectPixel(view, result, col, row, world_T_box);
      if (t < 0) continue;
      if (!std::isfinite(got.x())) continue;  // an edge pixel the rasteriser left out
      ++hits;
      worst = std::max(worst, (got - (box_T_cam.translation() + t * ray)).norm());
    }
  INFO("worst " << worst * 1000 << " mm over " << hits << " pixels");
  CHECK(hits > 300);
  CHECK(worst < 1e-3);
}

GPU_TEST_CASE("the rendered cube outline lies within 1 px of its projected edges", "[render]") {
  render::Renderer renderer(test::context(), {640, 480, render::kRenderObjectId});
  const render::Model cube = render::loadModel(test::vispModel("cube.cao"));
  const int model = renderer.addModel(cube);
  render::PerspectiveView view{kCamera, Eigen::Isometry3d::Identity(), 0.05, 20};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-0.8, 0.8);
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Isometry3d cam_T_cube = pose(angle(rng), angle(rng), angle(rng), {0.04, -0.04, 0.45});
    const auto result = renderer.render(view, {{model, cam_T_cube, 7}});
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> edges;
    const auto& p = cube.meshes[0].positions;  // the cube's corners (faces keep their own copies)
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        const float length = (p[i] - p[j]).norm();
        if (std::abs(length - 0.084f) < 1e-6f)
          edges.emplace_back(geometry::project(kCamera, cam_T_cube, p[i].cast<double>()),
                             geometry::project(kCamera, cam_T_cube, p[j].cast<double>()));
      }
    double worst = 0;
    int boundary = 0;
    for (int row = 1; row < 479; ++row)
      for (int col = 1; col < 639; ++col) {
        const auto id = [&](int c, int r) { return result.ids[std::size_t(r) * 640 + std::size_t(c)]; };
        if (id(col, row) != 7) continue;
        if (id(col - 1, row) == 7 && id(col + 1, row) == 7 && id(col, row - 1) == 7 && id(col, row + 1) == 7) continue;
        ++boundary;
        double nearest = 1e9;
        for (const auto& [a, b] : edges) nearest = std::min(nearest, distanceToSegment({double(col), double(row)}, a, b));
        worst = std::max(worst, nearest);
      }
    INFO("trial " << trial << ": " << boundary << " outline pixels, worst " << worst << " px");
    CHECK(boundary > 200);
    CHECK(worst <= 1.0);
  }
}

GPU_TEST_CASE("object ids follow depth order; top-down depth gives heights", "[render]") {
  render::Renderer renderer(test::context(), {200, 100, render::kRenderObjectId | render::kRenderDepth});
  const int box = renderer.addModel(boxModel({0.2f, 0.2f, 0.2f}));
  render::PerspectiveView view{{200, 100, 200, 200, 99.5, 49.5, {}}, Eigen::Isometry3d::Identity(), 0.05, 20};
  // The far box is centred; the near one covers its left half.
  const auto r = renderer.render(view, {{box, pose(0, 0, 0, {-0.1, -0.1, 2.0}), 1}, {box, pose(0, 0, 0, {-0.2, -0.1, 1.0}), 2}});
  CHECK(r.ids[50 * 200 + 95] == 2);
  CHECK(r.ids[50 * 200 + 105] == 1);
  CHECK(r.ids[5 * 200 + 5] == 0);
  CHECK(std::abs(r.depth[50 * 200 + 95] - 1.0f) < 1e-4f);
  CHECK(std::abs(r.depth[50 * 200 + 105] - 2.0f) < 1e-4f);
  CHECK(r.depth[5 * 200 + 5] == render::RenderResult::kEmpty);

  // 1 cm cells from (0, 1) down and right: a 0.2 m cube at (0.5, 0.3, 0.1) stands 0.3 m high.
  const render::TopDownView top{0.0, 1.0, 0.01, -1, 3};
  const auto h = renderer.render(top, {{box, pose(0, 0, 0, {0.5, 0.3, 0.1}), 3}});
  auto at = [&](double x, double y) {
    const int col = int(std::floor((x - top.min_x) / top.cell)), row = int(std::floor((top.max_y - y) / top.cell));
    return std::size_t(row) * 200 + std::size_t(col);
  };
  CHECK(std::abs(h.depth[at(0.6, 0.4)] - 0.3f) < 1e-4f);
  CHECK(h.ids[at(0.6, 0.4)] == 3);
  CHECK(h.depth[at(0.45, 0.4)] == render::RenderResult::kEmpty);
  CHECK(h.depth[at(0.6, 0.55)] == render::RenderResult::kEmpty);
  CHECK(h.depth[at(0.69, 0.31)] > 0.29f);  // just inside the far corner
}

GPU_TEST_CASE("colour renders are textured and lit", "[render]") {
  render::Renderer renderer(test::context(), {64, 64, render::kRenderColour});
  render::Model square;
  render::Mesh mesh;
  render::appendPolygon(mesh, {{-0.25f, -0.25f, 0}, {0.25f, -0.25f, 0}, {0.25f, 0.25f, 0}, {-0.25f, 0.25f, 0}});
  mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  mesh.material = 0;
  square.meshes.push_back(mesh);
  render::Texture t{"halves", 2, 1, {255, 0, 0, 255, 0, 0, 255, 255}};  // red left, blue right
  square.textures.push_back(t);
  square.materials.push_back({"m", Eigen::Vector4f(1, 1, 1, 1), 0});
  render::Node node;
  node.meshes.push_back(0);
  square.nodes.push_back(node);
  const int model = renderer.addModel(square);
  render::PerspectiveView view{{64, 64, 64, 64, 31.5, 31.5, {}}, Eigen::Isometry3d::Identity(), 0.05, 20};
  const auto r = renderer.render(view, {{model, pose(0, 0, 0, {0, 0, 1}), 1}});
  auto px = [&](int c, int row) { return &r.rgba[(std::size_t(row) * 64 + std::size_t(c)) * 4]; };
  // The square spans pixels 16..47; texel centres fall at u = 0.25 and 0.75.
  CHECK(px(24, 32)[0] > 240);  // the red half, facing the headlight: fully lit
  CHECK(px(24, 32)[2] < 16);
  CHECK(px(40, 32)[2] > 240);
  CHECK(px(2, 2)[0] == 0);  // background
}

GPU_TEST_CASE("a windowed render equals the whole render inside its window and is empty outside", "[render]") {
  render::Renderer renderer(test::context(), {320, 240, render::kRenderColour | render::kRenderDepth | render::kRenderObjectId});
  const int box = renderer.addModel(boxModel({0.3f, 0.2f, 0.25f}));
  const geometry::CameraModel camera{320, 240, 300, 300, 159.5, 119.5, {}};
  render::PerspectiveView view{camera, Eigen::Isometry3d::Identity(), 0.05, 20};
  const std::vector<render::Instance> instances{{box, pose(0.4, -0.5, 0.3, {-0.05, 0.02, 1.0}), 3}};
  const auto whole = renderer.render(view, instances);
  view.window = {70, 40, 201, 173};  // cuts through the box
  const auto part = renderer.render(view, instances);
  int inside_box = 0, mismatches = 0, outside_drawn = 0;
  for (int row = 0; row < 240; ++row)
    for (int col = 0; col < 320; ++col) {
      const std::size_t i = std::size_t(row) * 320 + std::size_t(col);
      const bool in = col >= 70 && col < 201 && row >= 40 && row < 173;
      if (in) {
        inside_box += whole.ids[i] == 3;
        mismatches += part.ids[i] != whole.ids[i] || part.depth[i] != whole.depth[i] ||
                      std::memcmp(&part.rgba[4 * i], &whole.rgba[4 * i], 4) != 0;
      } else {
        outside_drawn += part.ids[i] != 0 || part.depth[i] != render::RenderResult::kEmpty || part.rgba[4 * i + 3] != 255 ||
                         part.rgba[4 * i] != 0;
      }
    }
  INFO(inside_box << " box pixels inside the window");
  CHECK(inside_box > 2000);
  CHECK(mismatches == 0);
  CHECK(outside_drawn == 0);
  view.window = {400, 0, 500, 100};  // beyond the image
  CHECK_THROWS_WITH(renderer.render(view, instances), Catch::Contains("window"));
}
