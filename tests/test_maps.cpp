// Grid maps, planar geometry, obstacles and time-parameterised maps against brute force.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "engine/core/error.h"
#include "engine/maps/cell_runs.h"
#include "engine/maps/timed_map.h"

using namespace sensable;
using namespace sensable::maps;

namespace {

// The cell's closed square as a polygon.
Polygon square(const GridGeometry& g, Cell c) {
  const Eigen::Vector2d lo = g.origin + g.resolution * Eigen::Vector2d(c.col, c.row);
  return {lo, lo + Eigen::Vector2d(g.resolution, 0), lo + Eigen::Vector2d(g.resolution, g.resolution), lo + Eigen::Vector2d(0, g.resolution)};
}

Polygon randomConvex(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> u(-spread, spread);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 6; ++i) pts.emplace_back(u(rng), u(rng));
  const Eigen::Vector2d shift(u(rng) + 0.5, u(rng) + 0.5);
  Polygon hull = convexHull(pts);
  for (auto& v : hull) v += shift;
  return hull;
}

GridMap flatMap(int rows, int cols, double resolution = 0.02) {
  GridMap m(resolution, {0, 0}, rows, cols);
  m.add(kHeight, 0.0f);
  return m;
}

}  // namespace

TEST_CASE("grid geometry maps points to cells and back", "[maps]") {
  const GridMap m(0.05, {-1, 2}, 10, 20);
  const GridGeometry& g = m.geometry();
  CHECK(g.cellOf({-1, 2}) == Cell{0, 0});
  CHECK(g.cellOf({-0.951, 2.449}) == Cell{8, 0});
  CHECK(g.cellOf({-1.001, 2}).col == -1);
  CHECK(g.centre({3, 4}).isApprox(Eigen::Vector2d(-1 + 0.225, 2 + 0.175)));
  CHECK_FALSE(g.contains({0.0001, 2.1}));  // x beyond -1 + 20 * 0.05 = 0
  CHECK_THROWS_WITH(GridMap(0, {0, 0}, 1, 1), Catch::Contains("resolution"));
  CHECK_THROWS_WITH(GridMap(0.1, {0, 0}, 0, 1), Catch::Contains("at least one cell"));
  CHECK_THROWS_WITH(m.layer("height"), Catch::Contains("height: no such layer"));
}

TEST_CASE("a layer with NaN is refused naming the layer and cell", "[maps]") {
  GridMap m = flatMap(4, 5);
  m.layer(kHeight)(2, 3) = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_WITH(m.validate("room.yaml"), Catch::Contains("room.yaml: layer 'height': not finite at row 2, column 3"));
  CHECK_THROWS_AS(TimedMap(m, {}), InputError);
}

TEST_CASE("covered cells equal the cells whose squares meet the polygon", "[maps]") {
  std::mt19937 rng(7);
  const GridGeometry g{0.03, {0, 0}, 40, 40};
  for (int trial = 0; trial < 200; ++trial) {
    const Polygon p = randomConvex(rng, 0.3);
    const Coverage cover = coveredCells(p, g);
    Eigen::MatrixXi runs = Eigen::MatrixXi::Zero(g.rows, g.cols), brute = runs;
    for (const CellRun& r : cover.runs)
      for (int c = r.col_begin; c <= r.col_end; ++c) runs(r.row, c) += 1;
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.cols; ++c) brute(r, c) = intersects(p, square(g, {r, c}));
    INFO("trial " << trial);
    REQUIRE(runs == brute);
    const Eigen::AlignedBox2d box = bounds(p);
    CHECK(cover.off_map == ((box.min().array() < 0).any() || (box.max().array() > 1.2).any()));
  }
}

TEST_CASE("polygon helpers: hull, containment, separation, triangulation", "[maps]") {
  const Polygon r = rectangle(1, 0.5);
  CHECK(contains(r, {0.9, 0.4}));
  CHECK_FALSE(contains(r, {1.1, 0}));
  CHECK(intersects(r, transformed(r, {1.9, 0, 0})));
  CHECK_FALSE(intersects(r, transformed(r, {2.1, 0, 0})));
  CHECK_FALSE(intersects(r, transformed(r, {1.8, 1.2, std::numbers::pi / 4})));
  // The separating-axis gap: the distance for parallel faces, a lower bound on it
  // (vertex to vertex) for others, and not positive exactly where they meet.
  CHECK(separation(r, transformed(r, {2.3, 0, 0})) == Approx(0.3));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int i = 0; i < 500; ++i) {
    const Polygon a = transformed(r, {u(rng), u(rng), u(rng)}), b = transformed(rectangle(0.3, 0.2), {u(rng), u(rng), u(rng)});
    const double gap = separation(a, b);
    CHECK((gap <= 0) == intersects(a, b));
    if (gap <= 0) continue;
    double distance = 1e9;  // between disjoint convex polygons: from a vertex of one to an edge of the other
    for (const auto& [p, q] : {std::pair{&a, &b}, std::pair{&b, &a}})
      for (const Eigen::Vector2d& v : *p)
        for (std::size_t k = 0; k < q->size(); ++k) {
          const Eigen::Vector2d e0 = (*q)[k], e = (*q)[(k + 1) % q->size()] - e0;
          distance = std::min(distance, (e0 + std::clamp((v - e0).dot(e) / e.squaredNorm(), 0.0, 1.0) * e - v).norm());
        }
    CHECK(gap <= distance + 1e-12);
    CHECK(gap >= distance / std::numbers::sqrt2 - 1e-12);  // two rectangles' vertices: within 45 degrees of a face normal
  }
  CHECK(convexHull({{0, 0}, {1, 0}, {0.5, 0.2}, {1, 1}, {0, 1}}).size() == 4);
  const std::vector<Eigen::Vector2d> ell{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};  // an L, clockwise-agnostic
  double area = 0;
  for (const Polygon& t : triangulate(ell)) {
    CHECK(signedArea(t) > 0);
    area += signedArea(t);
  }
  CHECK(area == Approx(3.0));
  CHECK_THROWS_WITH(triangulate({{0, 0}, {1, 1}}), Catch::Contains("at least three"));
  const Polygon g = grown(r, 0.1);
  CHECK(contains(g, {1.09, 0.59}));
  CHECK_FALSE(contains(g, {1.2, 0}));
}

TEST_CASE("an obstacle's reference point: a bar's extent centre, anything stouter its area centroid", "[maps]") {
  // A right triangle: its area centroid is its vertices' mean, a third of each leg in,
  // and its extent centre along any axis lies elsewhere.
  const Polygon triangle{{0, 0}, {0.3, 0}, {0, 0.25}};
  CHECK((hullCentroid(triangle) - Eigen::Vector2d(0.1, 0.25 / 3)).norm() < 1e-12);
  CHECK((referencePoint(triangle, 0.3) - Eigen::Vector2d(0.1, 0.25 / 3)).norm() < 1e-12);
  // A bar whose pixels lost a corner: the extent along its axis still centres it.
  const Polygon bar{{-0.7, -0.03}, {0.62, -0.03}, {0.7, 0.0}, {0.7, 0.03}, {-0.7, 0.03}};
  CHECK(referencePoint(bar, 0).norm() < 1e-12);
  CHECK(hullCentroid(bar).x() < -0.001);
  // Points with no area: their mean.
  CHECK((hullCentroid({{0, 0}, {1, 0}}) - Eigen::Vector2d(0.5, 0)).norm() < 1e-12);
}

TEST_CASE("footprint statistics and maxima match brute force over the cells", "[maps]") {
  std::mt19937 rng(11);
  GridMap m = flatMap(50, 60);
  std::uniform_real_distribution<float> h(0, 0.2f);
  for (int r = 0; r < 50; ++r)
    for (int c = 0; c < 60; ++c) m.layer(kHeight)(r, c) = h(rng);
  m.add(kOccupancy, 0.0f)(10, 12) = 1.0f;
  const TimedMap map(m, {});
  const MapAtTime now = map.at(0);
  for (int trial = 0; trial < 100; ++trial) {
    const Polygon p = randomConvex(rng, 0.25);
    double sum = 0, squares = 0, top = -1, bottom = 1;
    int cells = 0, occupied = 0;
    for (int r = 0; r < 50; ++r)
      for (int c = 0; c < 60; ++c)
        if (intersects(p, square(m.geometry(), {r, c}))) {
          const double v = m.layer(kHeight)(r, c);
          sum += v, squares += v * v, top = std::max(top, v), bottom = std::min(bottom, v), ++cells;
          occupied += m.layer(kOccupancy)(r, c) > 0;
        }
    const FootprintStats s = now.footprint(p);
    REQUIRE(s.cells == cells);
    CHECK(s.occupied == occupied);
    if (cells == 0) continue;
    CHECK(s.mean_height == Approx(sum / cells).margin(1e-9));
    CHECK(s.height_variance == Approx(squares / cells - (sum / cells) * (sum / cells)).margin(1e-9));
    CHECK(s.max_height == Approx(top).margin(1e-7));
    CHECK(s.min_height == Approx(bottom).margin(1e-7));
    if (!s.off_map) CHECK(now.maxHeight(p) == Approx(top).margin(1e-7));
  }
}

TEST_CASE("standing obstacles are burned in; keep-out and terrain differ", "[maps]") {
  const Obstacle marker = Obstacle::box("marker", 0.1, 0.05, 0.01, {0.5, 0.5, 0});
  Obstacle tread = Obstacle::box("tread", 0.15, 0.15, 0.15, {0.2, 0.2, 0});
  tread.kind = ObstacleKind::Terrain;
  const TimedMap map(flatMap(50, 50), {marker, tread});
  CHECK(*map.terrain().at(kOccupancy, {0.5, 0.5}) == 1.0f);
  CHECK(*map.terrain().at(kHeight, {0.5, 0.5}) == Approx(0.01f));
  CHECK(*map.terrain().at(kOccupancy, {0.2, 0.2}) == 0.0f);
  CHECK(*map.terrain().at(kHeight, {0.2, 0.2}) == Approx(0.15f));
  CHECK(map.movingObstacles().empty());
}

TEST_CASE("the time-parameterised map predicts a rotating blade exactly", "[maps]") {
  Obstacle blade = Obstacle::box("blade", 0.6, 0.04, 0.5, {1.0, 1.0, 0.3});
  blade.angular_velocity = 0.7;   // rad/s, about its centre
  blade.velocity = {0.05, -0.02};  // and drifting
  const TimedMap map(flatMap(100, 100), {blade});
  REQUIRE(map.movingObstacles() == std::vector<int>{0});
  CHECK(*map.terrain().at(kOccupancy, {1.0, 1.0}) == 0.0f);  // moving obstacles stay out of the static layers
  for (double t : {0.0, 0.4, 2.5, 9.0}) {
    const MapAtTime at = map.at(t);
    const double yaw = 0.3 + 0.7 * t, cx = 1.0 + 0.05 * t, cy = 1.0 - 0.02 * t;
    const Pose2 pose = blade.poseAt(t);
    CHECK(pose.x == Approx(cx));
    CHECK(pose.y == Approx(cy));
    CHECK(std::cos(pose.yaw) == Approx(std::cos(yaw)));
    CHECK(std::sin(pose.yaw) == Approx(std::sin(yaw)));
    REQUIRE(at.movingPieces().size() == 1);
    const Polygon& placed = at.movingPieces()[0].outline;
    // The tip 0.55 m along the blade's axis lies on it; 0.1 m across does not.
    const Eigen::Vector2d axis(std::cos(yaw), std::sin(yaw)), across(-axis.y(), axis.x());
    const Eigen::Vector2d centre(cx, cy);
    CHECK(contains(placed, centre + 0.55 * axis));
    CHECK_FALSE(contains(placed, centre + 0.1 * across));
    CHECK(at.heightAt(centre + 0.55 * axis) == Approx(0.5));
    CHECK(at.heightAt(centre + 0.1 * across) == Approx(0.0));
    CHECK(at.movingContact(transformed(rectangle(0.01, 0.01), {cx + 0.3 * axis.x(), cy + 0.3 * axis.y(), 0})));
    const GridMap raster = at.rasterised();
    CHECK(*raster.at(kOccupancy, centre + 0.5 * axis) == 1.0f);
  }
}

TEST_CASE("obstacles refuse bad shapes and motion", "[maps]") {
  CHECK_THROWS_WITH(Obstacle::box("b", -1, 1, 0.1, {}), Catch::Contains("obstacle 'b': size"));
  CHECK_THROWS_WITH(Obstacle::box("b", 1, 1, -0.1, {}), Catch::Contains("height"));
  CHECK_THROWS_WITH(Obstacle::polygon("p", {{0, 0}, {1, 0}, {2, 0}}, 0.1, {}), Catch::Contains("has no area"));
  CHECK_THROWS_WITH(Obstacle::mesh("m", {{0, 0, 0}}, {{0, 1, 2}}, {}), Catch::Contains("index 1 out of range"));
  Obstacle o = Obstacle::box("fast", 1, 1, 0.1, {});
  o.angular_velocity = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(TimedMap(flatMap(5, 5), {o}), Catch::Contains("obstacle 'fast': velocity"));
  const Obstacle m = Obstacle::mesh("wedge", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0.3}, {0, 0, 0.3}}, {{0, 1, 2}, {0, 2, 3}}, {});
  CHECK(m.pieces.size() == 1);  // the vertical face has no area seen from above
  CHECK(m.pieces[0].top == Approx(0.3));
}
