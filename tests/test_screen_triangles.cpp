// The projected triangle form of the visibility ray pass against Moller-Trumbore in the
// camera frame, with triangles that cross the near plane.
#include <catch2/catch.hpp>

#include <random>

#include "engine/visibility/screen_triangles.h"
#include "engine/visibility/triangle_bvh.h"

using namespace sensable;
using namespace sensable::visibility;

namespace {

// The pass's test (visibility_rays.comp): the inverse depth at (u, v), or 0 for a miss.
double inverseDepth(const ScreenTriangle& t, double u, double v) {
  for (int k = 0; k < 3; ++k)
    if (t.rows[k][0] * u + t.rows[k][1] * v + t.rows[k][2] < 0) return 0;
  return t.rows[3][0] * u + t.rows[3][1] * v + t.rows[3][2];
}

}  // namespace

TEST_CASE("projected triangles meet the rays that Moller-Trumbore meets, at the same depth", "[visibility]") {
  geometry::CameraModel camera;
  camera.width = 160, camera.height = 120;
  camera.fx = camera.fy = 160, camera.cx = 79.5, camera.cy = 59.5;
  const double near_plane = 0.05, far_plane = 50;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> lateral(-1.5f, 1.5f), depth(-0.5f, 3.0f);
  std::uniform_real_distribution<double> pixel_u(-80, 240), pixel_v(-60, 180);
  int hits = 0, crossing = 0, checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::Vector3f t[3];
    for (Eigen::Vector3f& corner : t) corner = {lateral(rng), lateral(rng), depth(rng)};
    std::vector<ScreenTriangle> parts;
    appendScreenTriangles(t, camera, near_plane, far_plane, parts);
    const float z_min = std::min({t[0].z(), t[1].z(), t[2].z()}), z_max = std::max({t[0].z(), t[1].z(), t[2].z()});
    crossing += z_min < near_plane && z_max > near_plane;
    if (z_max <= near_plane) CHECK(parts.empty());
    for (int sample = 0; sample < 40; ++sample) {
      const double u = pixel_u(rng), v = pixel_v(rng);
      const Eigen::Vector3f ray(float((u - 0.5 - camera.cx) / camera.fx), float((v - 0.5 - camera.cy) / camera.fy), 1.0f);
      const float z = rayTriangle(Eigen::Vector3f::Zero(), ray, t[0], t[1], t[2]);
      const bool expected = z != TriangleBvh::kNoHit && z > near_plane;
      double w = 0;
      for (const ScreenTriangle& part : parts) w = std::max(w, inverseDepth(part, u, v));
      // Within a thousandth of a pixel of an edge, either answer is right.
      bool near_edge = false;
      for (const ScreenTriangle& part : parts)
        for (int k = 0; k < 3; ++k) near_edge |= std::abs(part.rows[k][0] * u + part.rows[k][1] * v + part.rows[k][2]) < 1e-3;
      if (near_edge) continue;
      ++checked;
      INFO("trial " << trial << " sample " << sample);
      REQUIRE((w > 0) == expected);
      if (expected) {
        ++hits;
        CHECK(std::abs(1.0 / w - z) < 1e-4 * z + 1e-6);
      }
    }
  }
  CHECK(crossing > 300);
  CHECK(hits > 2000);
  CHECK(checked > 70000);
}

TEST_CASE("projected triangles drop what lies wholly before the near or beyond the far plane, and edge-on triangles", "[visibility]") {
  geometry::CameraModel camera;
  camera.width = 160, camera.height = 120;
  camera.fx = camera.fy = 160, camera.cx = 79.5, camera.cy = 59.5;
  std::vector<ScreenTriangle> parts;
  const Eigen::Vector3f before[3] = {{0, 0, 0.01f}, {1, 0, 0.02f}, {0, 1, -1}};
  CHECK(appendScreenTriangles(before, camera, 0.05, 50, parts) == 0);
  const Eigen::Vector3f beyond[3] = {{0, 0, 60}, {1, 0, 61}, {0, 1, 70}};
  CHECK(appendScreenTriangles(beyond, camera, 0.05, 50, parts) == 0);
  const Eigen::Vector3f edge_on[3] = {{0, 0, 1}, {0, 0, 2}, {0, 1, 1}};  // in a plane through the camera centre
  CHECK(appendScreenTriangles(edge_on, camera, 0.05, 50, parts) == 0);
  const Eigen::Vector3f crossing[3] = {{0, 0, -1}, {1, 0, 2}, {0, 1, 2}};  // one corner behind: a quadrilateral, two parts
  CHECK(appendScreenTriangles(crossing, camera, 0.05, 50, parts) == 2);
  const Eigen::Vector3f ahead[3] = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  CHECK(appendScreenTriangles(ahead, camera, 0.05, 50, parts) == 1);
  CHECK(parts.size() == 3);
}

TEST_CASE("a projected triangle's bounds within the image hold its part inside, and only that", "[visibility]") {
  geometry::CameraModel camera;
  camera.width = 160, camera.height = 120;
  camera.fx = camera.fy = 160, camera.cx = 79.5, camera.cy = 59.5;
  const PlaneRegion image{0, 0, 160, 120};
  // Pixels (-40, 0), (-40, 120), (20, 60) at depth 1: inside the image only the tip,
  // u in [0, 20], v in [40, 80], though the whole triangle spans all rows.
  const auto at = [&](double u, double v) { return Eigen::Vector3f(float((u - 80) / 160), float((v - 60) / 160), 1.0f); };
  const Eigen::Vector3f tip[3] = {at(-40, 0), at(-40, 120), at(20, 60)};
  const PlaneRegion exact = projectedBoundsWithin(tip, camera, 0.05, image);
  CHECK(exact.u0 == Approx(0).margin(1e-9));
  CHECK(exact.u1 == Approx(20).epsilon(1e-6));
  CHECK(exact.v0 == Approx(40).epsilon(1e-6));
  CHECK(exact.v1 == Approx(80).epsilon(1e-6));
  const Eigen::Vector3f outside[3] = {at(-40, 0), at(-40, 120), at(-10, 60)};
  const PlaneRegion none = projectedBoundsWithin(outside, camera, 0.05, image);
  CHECK(none.u1 < none.u0);

  // Random triangles, some crossing the near plane: the bounds hold every sample of the
  // part inside.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> lateral(-3.0f, 3.0f), depth(-0.5f, 3.0f);
  int partial = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::Vector3f t[3];
    for (Eigen::Vector3f& corner : t) corner = {lateral(rng), lateral(rng), depth(rng)};
    std::vector<ScreenTriangle> parts;
    appendScreenTriangles(t, camera, 0.05, 50, parts);
    const PlaneRegion within = projectedBoundsWithin(t, camera, 0.05, image);
    PlaneRegion seen{1e30, 1e30, -1e30, -1e30};
    for (double v = 0.25; v < 120; v += 0.5)
      for (double u = 0.25; u < 160; u += 0.5)
        for (const ScreenTriangle& part : parts)
          if (inverseDepth(part, u, v) > 0)
            seen = {std::min(seen.u0, u), std::min(seen.v0, v), std::max(seen.u1, u), std::max(seen.v1, v)};
    INFO("trial " << trial);
    if (seen.u1 < seen.u0) continue;  // nothing inside
    CHECK(within.u0 >= -1e-9);
    CHECK(within.u1 <= 160 + 1e-9);
    CHECK(within.v0 >= -1e-9);
    CHECK(within.v1 <= 120 + 1e-9);
    CHECK(within.u0 <= seen.u0 + 1e-6);
    CHECK(within.u1 >= seen.u1 - 1e-6);
    CHECK(within.v0 <= seen.v0 + 1e-6);
    CHECK(within.v1 >= seen.v1 - 1e-6);
    partial += seen.u0 > 0.25 || seen.v0 > 0.25 || seen.u1 < 159.75 || seen.v1 < 119.75;
  }
  CHECK(partial > 50);
}
