// Maps from perception: the floor homography of a calibrated camera and the height
// map a range sensor accumulates, against direct projection and analytic ray casts.
#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "engine/core/error.h"
#include "engine/geometry/ground_plane.h"
#include "engine/maps/range_height_gpu.h"
#include "engine/maps/range_height_map.h"
#include "engine/perception/floor_mosaic.h"
#include "engine/graph/frame_graph.h"
#include "support/gpu_test.h"

using namespace sensable;

namespace {

geometry::CameraModel camera(int width = 320, int height = 240) {
  geometry::CameraModel c;
  c.width = width, c.height = height;
  c.fx = c.fy = 0.8 * width;
  c.cx = (width - 1) / 2.0, c.cy = (height - 1) / 2.0;
  return c;
}

// A head camera at `eye`, looking along +x and pitched down by `pitch`: the camera
// frame (x right, y down, z forward) in the world (z up).
Eigen::Isometry3d headCamera(const Eigen::Vector3d& eye, double pitch, double yaw = 0) {
  Eigen::Matrix3d look;  // columns: camera x, y, z in the world, before pitch and yaw
  look.col(0) = Eigen::Vector3d(0, -1, 0);
  look.col(1) = Eigen::Vector3d(0, 0, -1);
  look.col(2) = Eigen::Vector3d(1, 0, 0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                  Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix() * look;
  pose.translation() = eye;
  return pose;
}

// Depth along the optical axis of the floor and an axis-aligned box, by ray casting.
maps::DepthImage castDepth(const geometry::CameraModel& cam, const Eigen::Isometry3d& sensor_to_world,
                           const Eigen::AlignedBox3d& box) {
  maps::DepthImage image;
  image.width = cam.width, image.height = cam.height;
  image.depth.assign(std::size_t(cam.width) * std::size_t(cam.height), 0.0f);
  const Eigen::Vector3d origin = sensor_to_world.translation();
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray_camera((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);  // z = 1: t is the depth
      const Eigen::Vector3d ray = sensor_to_world.linear() * ray_camera;
      double best = std::numeric_limits<double>::infinity();
      if (ray.z() < 0) best = -origin.z() / ray.z();  // the floor
      double t0 = 0, t1 = best;  // slabs
      bool hit = true;
      for (int a = 0; a < 3 && hit; ++a) {
        if (std::abs(ray(a)) < 1e-12) {
          hit = origin(a) >= box.min()(a) && origin(a) <= box.max()(a);
          continue;
        }
        double ta = (box.min()(a) - origin(a)) / ray(a), tb = (box.max()(a) - origin(a)) / ray(a);
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta), t1 = std::min(t1, tb);
        hit = t0 <= t1;
      }
      if (hit) best = std::min(best, t0);
      if (std::isfinite(best)) image.depth[std::size_t(v) * std::size_t(cam.width) + std::size_t(u)] = float(best);
    }
  return image;
}

}  // namespace

TEST_CASE("the floor homography projects floor points as the camera does", "[perception]") {
  const geometry::CameraModel cam = camera();
  const Eigen::Isometry3d sensor = headCamera({0.2, -0.1, 1.4}, 0.6, 0.2);
  const Eigen::Isometry3d world_to_camera = sensor.inverse();
  const geometry::GroundPlane plane(cam, world_to_camera);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> x(1.0, 4.0), y(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d floor(x(rng), y(rng));
    const Eigen::Vector3d c = world_to_camera * Eigen::Vector3d(floor.x(), floor.y(), 0);
    const Eigen::Vector2d pixel(cam.fx * c.x() / c.z() + cam.cx, cam.fy * c.y() / c.z() + cam.cy);
    CHECK((plane.toPixel(floor) - pixel).norm() < 1e-9);
    Eigen::Vector2d back;
    REQUIRE(plane.toFloor(pixel, back));
    CHECK((back - floor).norm() < 1e-9);
  }
  // The top row of a camera pitched down only slightly looks above the horizon.
  const geometry::GroundPlane level(cam, headCamera({0, 0, 1.4}, 0.05).inverse());
  Eigen::Vector2d nowhere;
  CHECK_FALSE(level.toFloor({cam.cx, 0}, nowhere));
  CHECK(level.toFloor({cam.cx, cam.height - 1.0}, nowhere));
}

TEST_CASE("a pose with a non-orthonormal rotation is refused", "[perception]") {
  Eigen::Isometry3d skewed = headCamera({0, 0, 1.4}, 0.5);
  skewed.linear() *= 1.01;
  CHECK_THROWS_WITH(geometry::GroundPlane(camera(), skewed.inverse()), Catch::Contains("rotation"));
  maps::RangeHeightMap map(maps::GridMap::covering({0, -1}, {3, 1}, 0.02).geometry());
  const geometry::CameraModel cam = camera(32, 24);
  maps::DepthImage depth{32, 24, std::vector<float>(32 * 24, 1.0f)};
  CHECK_THROWS_WITH(map.add(depth, cam, skewed), Catch::Contains("rotation"));
  maps::DepthImage small{16, 24, std::vector<float>(16 * 24, 1.0f)};
  CHECK_THROWS_WITH(map.add(small, cam, headCamera({0, 0, 1.4}, 0.5)), Catch::Contains("depth image"));
}

TEST_CASE("range images of a box build its height map within 5 mm", "[perception]") {
  const geometry::CameraModel cam = camera(320, 240);
  const Eigen::AlignedBox3d box(Eigen::Vector3d(1.9, -0.15, 0), Eigen::Vector3d(2.2, 0.1, 0.25));
  const maps::GridGeometry grid = maps::GridMap::covering({0.5, -1.5}, {3.5, 1.5}, 0.02).geometry();
  maps::RangeHeightMap map(grid);
  // Two views as the sensor walks and turns: each sees faces the other does not.
  map.add(castDepth(cam, headCamera({0.0, 0.0, 1.4}, 0.6), box), cam, headCamera({0.0, 0.0, 1.4}, 0.6));
  map.add(castDepth(cam, headCamera({0.6, 0.8, 1.4}, 0.7, -0.5), box), cam, headCamera({0.6, 0.8, 1.4}, 0.7, -0.5));
  const maps::GridMap heights = map.heights();
  const auto& h = heights.layer(maps::kHeight);
  int top = 0, floor = 0, holes = 0;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      const Eigen::Vector2d p = grid.centre({r, c});
      if (std::isnan(h(r, c))) {
        ++holes;
        continue;
      }
      // A cell inside the box's top by two cells; or on the floor two cells clear of it.
      const Eigen::AlignedBox2d footprint(box.min().head<2>(), box.max().head<2>());
      const double margin = 2 * grid.resolution;
      if (Eigen::AlignedBox2d(footprint.min().array() + margin, footprint.max().array() - margin).contains(p)) {
        CHECK(std::abs(h(r, c) - 0.25) <= 0.005);
        ++top;
      } else if (!Eigen::AlignedBox2d(footprint.min().array() - margin, footprint.max().array() + margin).contains(p)) {
        // Behind the box (seen from both views) the floor may be hidden: holes, not errors.
        CHECK(std::abs(h(r, c)) <= 0.005);
        ++floor;
      }
    }
  CHECK(top > 60);
  CHECK(floor > 5000);
  CHECK(holes > 0);  // beyond the views and in the box's shadow
  // The median filter removes a single spike a time-of-flight edge can leave: one
  // floor pixel's return comes from a tenth of the way short of the floor.
  const Eigen::Isometry3d sensor = headCamera({0.0, 0.0, 1.4}, 0.6);
  maps::DepthImage depth = castDepth(cam, sensor, box);
  const Eigen::Vector3d seen_camera = sensor.inverse() * Eigen::Vector3d(3.0, -0.8, 0.0);
  const int u = int(std::lround(cam.fx * seen_camera.x() / seen_camera.z() + cam.cx));
  const int v = int(std::lround(cam.fy * seen_camera.y() / seen_camera.z() + cam.cy));
  float& d = depth.depth[std::size_t(v) * std::size_t(cam.width) + std::size_t(u)];
  d *= 0.9f;
  const Eigen::Vector3d spike = sensor * Eigen::Vector3d((u - cam.cx) / cam.fx * d, (v - cam.cy) / cam.fy * d, d);
  maps::RangeHeightMap with_spike(grid);
  with_spike.add(depth, cam, sensor);
  const maps::Cell cell = grid.cellOf(spike.head<2>());
  CHECK(with_spike.raw()(cell.row, cell.col) == Approx(spike.z()).margin(1e-4));  // there before filtering
  CHECK(spike.z() > 0.1);
  CHECK(std::abs(with_spike.heights().layer(maps::kHeight)(cell.row, cell.col)) <= 0.005);  // gone after
}

GPU_TEST_CASE("the GPU range height map matches the CPU reference on a box", "[perception][gpu]") {
  const geometry::CameraModel cam = camera(320, 240);
  const Eigen::AlignedBox3d box(Eigen::Vector3d(1.9, -0.15, 0), Eigen::Vector3d(2.2, 0.1, 0.25));
  const maps::GridGeometry grid = maps::GridMap::covering({0.5, -1.5}, {3.5, 1.5}, 0.02).geometry();
  maps::RangeHeightMap cpu(grid);
  maps::GpuRangeHeightMap gpu(test::context(), grid, cam);
  for (const Eigen::Isometry3d& sensor : {headCamera({0.0, 0.0, 1.4}, 0.6), headCamera({0.6, 0.8, 1.4}, 0.7, -0.5)}) {
    const maps::DepthImage depth = castDepth(cam, sensor, box);
    cpu.add(depth, cam, sensor);
    gpu.add(depth, sensor);
  }
  const auto& expected = cpu.heights().layer(maps::kHeight);
  const auto& got = gpu.heights().layer(maps::kHeight);
  // The GPU projects in float, the CPU in double: a point on a cell border may fall on
  // either side, so a few cells may differ in coverage; none by more than 5 mm where
  // both have a height, and the box top agrees everywhere.
  int both = 0, coverage_differs = 0, off = 0;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      if (std::isnan(expected(r, c)) != std::isnan(got(r, c))) {
        ++coverage_differs;
        continue;
      }
      if (std::isnan(expected(r, c))) continue;
      ++both;
      off += std::abs(expected(r, c) - got(r, c)) > 0.005f;
    }
  CHECK(both > 5000);
  CHECK(coverage_differs <= both / 200);
  CHECK(off <= both / 500);  // the median may pick a neighbour across a box edge
  const maps::Cell top = grid.cellOf({2.05, -0.02});
  CHECK(got(top.row, top.col) == Approx(0.25).margin(0.005));
  // reset() forgets the map; a wrong-size depth image is refused by name.
  gpu.reset();
  CHECK(std::isnan(gpu.heights().layer(maps::kHeight)(top.row, top.col)));
  const maps::DepthImage small{16, 24, std::vector<float>(16 * 24, 1.0f)};
  CHECK_THROWS_WITH(gpu.add(small, headCamera({0, 0, 1.4}, 0.5)), Catch::Contains("depth image"));
  const auto& timings = gpu.timings();
  CHECK(timings.passes.size() == 2);
}

GPU_TEST_CASE("the floor mosaic warps views as cv::warpPerspective does; newer views overwrite", "[perception][gpu]") {
  const geometry::CameraModel cam = camera(320, 240);
  // A smooth random texture: blurred noise, the kind of floor a mosaic shows.
  cv::Mat noise(cam.height, cam.width, CV_8U), frame;
  cv::randu(noise, 0, 255);
  cv::GaussianBlur(noise, frame, {0, 0}, 3.0);
  cv::normalize(frame, frame, 0, 255, cv::NORM_MINMAX);
  const maps::GridGeometry floor{0.01, {0.8, -1.2}, 240, 240};  // rows, cols
  REQUIRE(floor.cols % 4 == 0);
  perception::FloorMosaic mosaic(test::context(), floor, cam);
  const Eigen::Isometry3d sensor = headCamera({0.0, 0.0, 1.4}, 0.6, 0.1);
  mosaic.add({frame.data, frame.total()}, sensor.inverse());
  // OpenCV from the same cell-to-pixel map.
  cv::Mat m(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.at<double>(i, j) = mosaic.cellToPixel()(i, j);
  cv::Mat expected(floor.rows, floor.cols, CV_8U, cv::Scalar(0));
  cv::warpPerspective(frame, expected, m, expected.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_TRANSPARENT);
  const perception::MaskView image = mosaic.image(), seen = mosaic.seen();
  double sum = 0;
  int compared = 0, seen_cells = 0, worst = 0;
  for (int r = 0; r < floor.rows; ++r)
    for (int c = 0; c < floor.cols; ++c) {
      if (!seen.data[std::size_t(r) * seen.stride + std::size_t(c)]) continue;
      ++seen_cells;
      // Away from the frame's edge, where OpenCV's and our border rules differ.
      const Eigen::Vector3d p = mosaic.cellToPixel() * Eigen::Vector3d(c, r, 1);
      const Eigen::Vector2d uv = p.hnormalized();
      if (uv.x() < 1 || uv.y() < 1 || uv.x() > cam.width - 2 || uv.y() > cam.height - 2) continue;
      const int d = std::abs(int(image.data[std::size_t(r) * image.stride + std::size_t(c)]) - int(expected.at<uchar>(r, c)));
      sum += d, worst = std::max(worst, d), ++compared;
    }
  REQUIRE(compared > 10000);
  CHECK(sum / compared <= 1.0);
  CHECK(worst <= 3);
  // A second view from elsewhere overwrites what it covers and keeps the rest.
  const std::vector<std::uint8_t> before(image.data, image.data + std::size_t(floor.rows) * floor.cols);
  const cv::Mat white(cam.height, cam.width, CV_8U, cv::Scalar(255));
  mosaic.add({white.data, white.total()}, headCamera({1.0, 0.8, 1.4}, 0.9, -1.2).inverse());
  int overwritten = 0, kept = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    if (!before[i] && !mosaic.seen().data[i]) continue;
    if (mosaic.image().data[i] == 255) ++overwritten;
    else if (mosaic.image().data[i] == before[i]) ++kept;
  }
  CHECK(overwritten > 1000);
  CHECK(kept > 1000);
  CHECK_THROWS_WITH(mosaic.add({white.data, 100}, sensor.inverse()), Catch::Contains("320x240 gray"));
}

GPU_TEST_CASE("obstacles segmented from the floor mosaic land in the occupancy layer", "[perception][gpu]") {
  const geometry::CameraModel cam = camera(320, 240);
  const Eigen::Isometry3d sensor = headCamera({0.0, 0.0, 1.4}, 0.6);
  // A light floor, a dark mat at (2.0, 0.2) and dark specks the opening removes.
  cv::Mat noise(cam.height, cam.width, CV_8U), frame;
  cv::randu(noise, 110, 150);
  cv::GaussianBlur(noise, frame, {0, 0}, 1.5);
  const Eigen::Vector2d mat_lo(1.85, 0.05), mat_hi(2.15, 0.35);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      Eigen::Vector2d floor;
      const geometry::GroundPlane plane(cam, sensor.inverse());
      if (plane.toFloor({u, v}, floor) && (floor.array() >= mat_lo.array()).all() && (floor.array() <= mat_hi.array()).all())
        frame.at<uchar>(v, u) = 30;
    }
  cv::RNG rng(5);
  for (int i = 0; i < 40; ++i) frame.at<uchar>(rng.uniform(120, cam.height), rng.uniform(0, cam.width)) = 20;
  const maps::GridGeometry floor{0.01, {0.8, -1.2}, 240, 240};
  perception::FloorObstacleOptions options;
  options.floor_low = 90, options.floor_high = 170, options.open_radius = 1;
  perception::FloorMosaic mosaic(test::context(), floor, cam, options);
  mosaic.add({frame.data, frame.total()}, sensor.inverse());
  // The CPU reference from the GPU's own mosaic: the range test, then cv::morphologyEx.
  const perception::MaskView image = mosaic.image(), seen = mosaic.seen(), obstacles = mosaic.obstacles();
  cv::Mat expected(floor.rows, floor.cols, CV_8U);
  for (int r = 0; r < floor.rows; ++r)
    for (int c = 0; c < floor.cols; ++c) {
      const std::uint8_t g = image.data[std::size_t(r) * image.stride + std::size_t(c)];
      expected.at<uchar>(r, c) = seen.data[std::size_t(r) * seen.stride + std::size_t(c)] && (g < 90 || g > 170) ? 255 : 0;
    }
  const int before_opening = cv::countNonZero(expected);
  cv::morphologyEx(expected, expected, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  int differ = 0;
  for (int r = 0; r < floor.rows; ++r)
    for (int c = 0; c < floor.cols; ++c) differ += (obstacles.data[std::size_t(r) * obstacles.stride + std::size_t(c)] != 0) != (expected.at<uchar>(r, c) != 0);
  CHECK(differ == 0);
  CHECK(cv::countNonZero(expected) < before_opening);  // the specks were there, and went
  // The mat's cells are occupied; the floor around it is not.
  const maps::GridMap occupancy = mosaic.occupancyMap();
  CHECK(*occupancy.at(maps::kOccupancy, {2.0, 0.2}) == 1.0f);
  CHECK(*occupancy.at(maps::kOccupancy, {1.5, -0.4}) == 0.0f);
  int occupied = 0;
  for (int r = 0; r < floor.rows; ++r)
    for (int c = 0; c < floor.cols; ++c) occupied += occupancy.layer(maps::kOccupancy)(r, c) > 0.5f;
  CHECK(occupied == Approx(30 * 30).epsilon(0.1));  // the 0.3 m mat at 1 cm
  perception::FloorObstacleOptions bad;
  bad.floor_low = 200, bad.floor_high = 100;
  CHECK_THROWS_WITH(perception::FloorMosaic(test::context(), floor, cam, bad), Catch::Contains("floor range"));
}
