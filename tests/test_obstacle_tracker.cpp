// The obstacle tracker (thesis §4.6) on synthetic detections at the overhead camera's
// 25 fps: velocities, association, track life cycle and the map it feeds.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "engine/core/error.h"
#include "engine/maps/obstacle_tracker.h"
#include "engine/maps/timed_map.h"

using namespace sensable;
using namespace sensable::maps;

namespace {

constexpr double kFrame = 1.0 / 25;

// A blob seen by the camera: the true pose with noise; the orientation of a bar only
// up to a half turn.
ObstacleDetection seen(const Pose2& truth, std::mt19937& rng, double position_sigma = 0.005, double angle_sigma = 0.0175) {
  std::normal_distribution<double> p(0, position_sigma), a(0, angle_sigma);
  ObstacleDetection d;
  d.position = {truth.x + p(rng), truth.y + p(rng)};
  d.orientation = std::fmod(truth.yaw + a(rng) + 100 * std::numbers::pi, std::numbers::pi);
  d.half_length = 0.4, d.half_width = 0.03;
  return d;
}

}  // namespace

TEST_CASE("a spinning blade's angular velocity is known within 2 % after 1 s at 25 fps", "[obstacles]") {
  // Orientation noise of 0.5 degrees, about what a blob's second moments give for a
  // blade some 80 pixels long; 20 noise draws per rate, every one within 2 %.
  for (const double rate : {1.5, -0.8, 3.0})
    for (unsigned seed = 1; seed <= 20; ++seed) {
      INFO("yaw rate " << rate << ", seed " << seed);
      std::mt19937 rng(seed);
      ObstacleTracker tracker;
      const Pose2 hub{2.0, 1.0, 0.3};
      for (int frame = 0; frame <= 25; ++frame) {
        const double t = frame * kFrame;
        tracker.update(t, {seen({hub.x, hub.y, hub.yaw + rate * t}, rng, 0.005, 0.0087)});
      }
      REQUIRE(tracker.tracks().size() == 1);
      const ObstacleTrack& track = tracker.tracks().front();
      CHECK(track.confirmed);
      CHECK(std::abs(track.state(5) - rate) <= 0.02 * std::abs(rate));
      CHECK(std::hypot(track.state(3), track.state(4)) < 0.05);  // it only turns
    }
}

TEST_CASE("a moving box's map extrapolates to where it will be", "[obstacles]") {
  std::mt19937 rng(3);
  ObstacleTracker tracker;
  const Eigen::Vector2d start{0.5, 2.0}, velocity{0.3, -0.1};
  double t = 0;
  for (int frame = 0; frame <= 50; ++frame) {
    t = 10.0 + frame * kFrame;  // the tracker's clock need not start at 0
    const Eigen::Vector2d at = start + velocity * (t - 10.0);
    tracker.update(t, {seen({at.x(), at.y(), 0.2}, rng)});
  }
  const std::vector<Obstacle> obstacles = tracker.obstacles();
  REQUIRE(obstacles.size() == 1);
  CHECK((obstacles[0].velocity - velocity).norm() < 0.02);
  // Half a second ahead, on the map's clock (the tracker's).
  const Pose2 predicted = obstacles[0].poseAt(t + 0.5);
  const Eigen::Vector2d truth = start + velocity * (t + 0.5 - 10.0);
  CHECK((predicted.position() - truth).norm() < 0.02);
  // The box is a moving keep-out obstacle of a time-parameterised map.
  GridMap terrain = GridMap::covering({0, 0}, {4, 4}, 0.02);
  terrain.add(kHeight, 0.0f);
  const TimedMap map(std::move(terrain), obstacles);
  REQUIRE(map.movingObstacles().size() == 1);
  CHECK(map.at(t + 0.5).heightAt(truth) > 0);
}

TEST_CASE("crossing obstacles keep their tracks; tracks appear and disappear", "[obstacles]") {
  std::mt19937 rng(9);
  ObstacleTrackerOptions options;
  options.confirm_hits = 3, options.drop_misses = 4;
  ObstacleTracker tracker(options);
  // Two carts crossing at right angles through (2, 2) at t = 1 s, and a third that
  // shows up late.
  auto cart_a = [](double t) { return Pose2{1.0 + 1.0 * t, 2.0, 0.0}; };
  auto cart_b = [](double t) { return Pose2{2.0, 1.0 + 1.0 * t, 1.5707963}; };
  int id_a = -1, id_b = -1;
  for (int frame = 0; frame <= 50; ++frame) {
    const double t = frame * kFrame;
    std::vector<ObstacleDetection> seen_now{seen(cart_a(t), rng), seen(cart_b(t), rng)};
    if (frame >= 40) seen_now.push_back(seen({0.5, 0.5, 0.0}, rng));
    tracker.update(t, seen_now);
    if (frame == 10) {
      REQUIRE(tracker.tracks().size() == 2);
      for (const ObstacleTrack& tr : tracker.tracks()) (tr.state(0) < 1.5 ? id_a : id_b) = tr.id;
    }
    if (frame == 41) CHECK(tracker.obstacles().size() == 2);  // the newcomer is still tentative
  }
  REQUIRE(tracker.tracks().size() == 3);
  CHECK(tracker.obstacles().size() == 3);
  for (const ObstacleTrack& tr : tracker.tracks()) {
    if (tr.id == id_a) CHECK(tr.state(0) == Approx(cart_a(50 * kFrame).x).margin(0.03));
    if (tr.id == id_b) CHECK(tr.state(1) == Approx(cart_b(50 * kFrame).y).margin(0.03));
  }
  // Nothing seen for drop_misses frames: every track is dropped.
  for (int frame = 51; frame <= 54; ++frame) tracker.update(frame * kFrame, {});
  CHECK(tracker.tracks().empty());
}

TEST_CASE("the tracker refuses bad input by name", "[obstacles]") {
  ObstacleTrackerOptions bad;
  bad.position_sigma = 0;
  CHECK_THROWS_WITH(ObstacleTracker(bad), Catch::Contains("position_sigma"));
  bad = {};
  bad.confirm_hits = 0;
  CHECK_THROWS_WITH(ObstacleTracker(bad), Catch::Contains("confirm_hits"));
  ObstacleTracker tracker;
  tracker.update(1.0, {});
  CHECK_THROWS_WITH(tracker.update(0.5, {}), Catch::Contains("went back"));
  ObstacleDetection nan;
  nan.position = {std::nan(""), 0};
  CHECK_THROWS_WITH(tracker.update(2.0, {nan}), Catch::Contains("detection 0"));
  CHECK_THROWS_WITH(tracker.obstacles(-0.01), Catch::Contains("margin"));
}

TEST_CASE("the map's outlines grow by the outline margin, or by the margin asked for", "[obstacles]") {
  ObstacleTrackerOptions options;
  options.outline_margin = 0.03;
  ObstacleTracker tracker(options);
  std::mt19937 rng(4);
  for (int frame = 0; frame <= 10; ++frame) {
    ObstacleDetection d = seen({1.0, 1.0, 0.2}, rng);
    d.outline = rectangle(d.half_length, d.half_width);
    tracker.update(frame * kFrame, {d});
  }
  // The seen 80 x 6 cm rectangle, grown on every side: its area whatever its turn.
  for (const double margin : {0.0, 0.01})
    CHECK(signedArea(tracker.obstacles(margin).at(0).pieces.front().outline) == Approx((0.8 + 2 * margin) * (0.06 + 2 * margin)));
  CHECK(signedArea(tracker.obstacles().at(0).pieces.front().outline) == Approx(0.86 * 0.12));
}

TEST_CASE("an obstacle hidden under the robot's body keeps its track", "[obstacles]") {
  std::mt19937 rng(4);
  ObstacleTrackerOptions options;
  options.drop_misses = 3;
  ObstacleTracker tracker(options);
  // One under the body's middle, one whose centre is beside the body but whose end
  // reaches under it.
  const Pose2 marker{1.0, 1.0, 0.0}, edge{1.0, 1.22, 0.0};
  for (int frame = 0; frame < 10; ++frame) tracker.update(frame * kFrame, {seen(marker, rng), seen(edge, rng)});
  REQUIRE(tracker.obstacles().size() == 2);
  // The robot walks over them for a second: no detections, but the tracks stay.
  const Polygon body = transformed(rectangle(0.3, 0.2), {1.05, 1.0, 0.0});
  for (int frame = 10; frame < 35; ++frame) tracker.update(frame * kFrame, {}, &body);
  REQUIRE(tracker.obstacles().size() == 2);
  for (const Obstacle& o : tracker.obstacles()) {
    CHECK_FALSE(o.moving());
    const Pose2& truth = o.pose.y > 1.1 ? edge : marker;
    CHECK((o.poseAt(35 * kFrame).position() - truth.position()).norm() < 0.02);
  }
  // Out from under the body and still unseen, it is dropped.
  for (int frame = 35; frame < 38; ++frame) tracker.update(frame * kFrame, {});
  CHECK(tracker.tracks().empty());
}

TEST_CASE("a standing marker stands still in the map, with the outline it was seen with", "[obstacles]") {
  std::mt19937 rng(12);
  ObstacleTracker tracker;
  // A triangle; its detections' frame is its centroid and the blob's major axis.
  const Polygon triangle{{-0.15, -0.1}, {0.3, -0.1}, {-0.15, 0.2}};
  const Pose2 where{2.0, 1.5, 0.4};
  for (int frame = 0; frame < 100; ++frame) {
    ObstacleDetection d = seen(where, rng);
    d.outline = triangle;
    tracker.update(frame * kFrame, {d});
  }
  const std::vector<Obstacle> obstacles = tracker.obstacles();
  REQUIRE(obstacles.size() == 1);
  CHECK_FALSE(obstacles[0].moving());
  REQUIRE(obstacles[0].pieces.size() == 1);  // a convex outline is one piece
  const Polygon placed = transformed(obstacles[0].pieces[0].outline, obstacles[0].pose), truth = transformed(triangle, where);
  REQUIRE(placed.size() == 3);
  for (const Eigen::Vector2d& corner : truth) {
    double nearest = 1e9;
    for (const Eigen::Vector2d& p : placed) nearest = std::min(nearest, (p - corner).norm());
    CHECK(nearest < 0.02);
  }
  // The same marker pushed along at 20 cm/s moves in the map.
  ObstacleTracker pushed;
  for (int frame = 0; frame < 100; ++frame) {
    const double t = frame * kFrame;
    pushed.update(t, {seen({where.x + 0.2 * t, where.y, where.yaw}, rng)});
  }
  REQUIRE(pushed.obstacles().size() == 1);
  CHECK(pushed.obstacles()[0].moving());
  CHECK(pushed.obstacles()[0].velocity.x() == Approx(0.2).margin(0.03));
}

TEST_CASE("a marker partly in the robot's shadow is tracked from what shows, and cut-off views move no track", "[obstacles]") {
  std::mt19937 rng(21);
  ObstacleTrackerOptions options;
  options.drop_misses = 3;
  ObstacleTracker tracker(options);
  const Polygon shadow = transformed(rectangle(0.3, 0.3), {1.0, 1.0, 0.0});  // x up to 1.3
  // Dropped beside the robot: only the part beyond the shadow shows (which reaches a
  // little into it, as the localiser's hidden floor has a margin), a blob centred 8 cm
  // off the marker's centre. It is new, so it starts a track, which it confirms.
  const Pose2 marker{1.3, 1.0, 0.0};
  auto cut = [&] {
    ObstacleDetection d = seen({1.38, 1.0, 0.0}, rng);
    d.half_length = 0.1, d.outline = rectangle(0.1, 0.03);
    return d;
  };
  for (int frame = 0; frame < 5; ++frame) tracker.update(frame * kFrame, {cut()}, &shadow);
  REQUIRE(tracker.obstacles().size() == 1);
  // The robot steps away: the whole marker shows, away from the partial track's centre.
  // It is tracked whole, and the partial track, seen no more, is dropped.
  for (int frame = 5; frame < 30; ++frame) {
    ObstacleDetection d = seen(marker, rng);
    d.half_length = 0.2, d.outline = rectangle(0.2, 0.03);
    tracker.update(frame * kFrame, {d});
  }
  REQUIRE(tracker.obstacles().size() == 1);
  CHECK((tracker.tracks()[0].state.head<2>() - marker.position()).norm() < 0.02);
  // It comes back into the shadow: cut-off views keep its track where it is.
  for (int frame = 30; frame < 130; ++frame) tracker.update(frame * kFrame, {cut()}, &shadow);
  REQUIRE(tracker.tracks().size() == 1);
  CHECK((tracker.tracks()[0].state.head<2>() - marker.position()).norm() < 0.02);
  CHECK(tracker.tracks()[0].hits >= 125);
  // Four seconds in the shadow leave it as sure of its place as it was: a marker
  // dropped half a metre off is another marker, not this one moved.
  ObstacleDetection dropped = seen({1.3, 1.5, 0.0}, rng);
  dropped.outline = rectangle(0.4, 0.03);
  tracker.update(130 * kFrame, {cut(), dropped}, &shadow);
  REQUIRE(tracker.tracks().size() == 2);
  CHECK((tracker.tracks()[0].state.head<2>() - marker.position()).norm() < 0.02);
}

TEST_CASE("a square marker's axis is noise: it keeps one track that neither turns nor moves", "[obstacles]") {
  // Second moments of a square blob give an axis anywhere in the half turn, frame to
  // frame; its half sides differ by pixel noise alone.
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> any_axis(0, std::numbers::pi), side(0.098, 0.102);
  std::normal_distribution<double> noise(0, 0.003);
  const Eigen::Vector2d centre{1.2, 1.0};
  const Polygon square = rectangle(0.1, 0.1);
  ObstacleTracker tracker;
  for (int frame = 0; frame < 125; ++frame) {
    ObstacleDetection d;
    d.position = centre + Eigen::Vector2d(noise(rng), noise(rng));
    d.orientation = any_axis(rng);
    d.half_length = side(rng), d.half_width = side(rng);
    // The outline in the detection's frame: the square turned back by the axis.
    d.outline = transformed(square, {0, 0, std::numbers::pi / 4 - d.orientation});
    tracker.update(frame * kFrame, {d});
  }
  REQUIRE(tracker.tracks().size() == 1);
  CHECK(tracker.tracks()[0].id == 1);
  CHECK(tracker.tracks()[0].hits == 125);
  const std::vector<Obstacle> obstacles = tracker.obstacles();
  REQUIRE(obstacles.size() == 1);
  CHECK_FALSE(obstacles[0].moving());
  // Its outline is still the square, placed where it lies (corners within 2 cm).
  const Polygon placed = transformed(obstacles[0].pieces[0].outline, obstacles[0].pose);
  for (const Eigen::Vector2d& corner : transformed(square, {centre.x(), centre.y(), std::numbers::pi / 4})) {
    double nearest = 1e9;
    for (const Eigen::Vector2d& p : placed) nearest = std::min(nearest, (p - corner).norm());
    CHECK(nearest < 0.02);
  }
}

TEST_CASE("a spinning blade under the body turns on where it was seen, whatever noise its centre's velocity holds", "[obstacles]") {
  // The overhead camera's blades: a blob's extent jumps by a centimetre at some
  // angles, for a few frames, which the filter reads as a centre velocity of some
  // cm/s. Right after one, the robot's body covers the hub for 2 s and only the tips
  // show, cut off. The track must not coast on that velocity (the map does not move a
  // blade's centre either), nor lose the blade and start a second track.
  std::mt19937 rng(41);
  const Eigen::Vector2d hub{2.0, 1.0};
  const double rate = 0.63, half_length = 0.7;
  auto blade = [&](double t, double offset) {
    ObstacleDetection d = seen({hub.x() + offset, hub.y(), 0.2 + rate * t}, rng, 0.002, 0.003);
    d.half_length = half_length, d.outline = rectangle(half_length, 0.03);
    return d;
  };
  ObstacleTracker tracker;
  int frame = 0;
  for (; frame < 100; ++frame) tracker.update(frame * kFrame, {blade(frame * kFrame, 0)});
  for (const int end = frame + 6; frame < end; ++frame) tracker.update(frame * kFrame, {blade(frame * kFrame, 0.01)});
  REQUIRE(tracker.tracks().size() == 1);
  const ObstacleTrack before = tracker.tracks()[0];
  REQUIRE_FALSE(tracker.translates(before));
  REQUIRE(std::hypot(before.state(3), before.state(4)) > 0.01);  // the glitch left a velocity
  const Polygon body = transformed(rectangle(0.3, 0.3), {hub.x(), hub.y(), 0.0});
  for (const int end = frame + 50; frame < end; ++frame) {
    // The tips beyond the body: from 0.25 m out (inside it at any angle) to the end.
    const double t = frame * kFrame, yaw = 0.2 + rate * t, middle = (0.25 + half_length) / 2, half = (half_length - 0.25) / 2;
    std::vector<ObstacleDetection> tips;
    for (const double side : {1.0, -1.0}) {
      ObstacleDetection d = blade(t, 0);
      d.position = hub + side * middle * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
      d.half_length = half, d.outline = rectangle(half, 0.03);
      tips.push_back(d);
    }
    tracker.update(t, tips, &body);
  }
  REQUIRE(tracker.tracks().size() == 1);
  const ObstacleTrack& track = tracker.tracks()[0];
  CHECK(track.id == before.id);
  CHECK((track.state.head<2>() - before.state.head<2>()).norm() < 1e-9);
  CHECK((track.state.head<2>() - hub).norm() < 0.02);  // the glitch's centimetre, no more
  const double truth = 0.2 + rate * (frame - 1) * kFrame;
  CHECK(std::abs(std::remainder(track.state(2) - truth, std::numbers::pi)) < 0.01);
}
