// The tracker's CPU side: control-node placement and reprojection, node Jacobians against finite differences, IRLS with Tukey
// weights under outliers and competing hypotheses, the confidence measure, and the
// constant-velocity EKF on SE(3).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <random>

#include "engine/geometry/projection.h"
#include "engine/track/control_nodes.h"
#include "engine/track/irls.h"
#include "engine/track/jacobian.h"
#include "engine/core/error.h"
#include "engine/track/pose_filter.h"
#include "engine/track/tracker_config.h"

using namespace sensable;
using geometry::Vector6d;

namespace {

const geometry::CameraModel kCamera{640, 480, 600, 610, 320.5, 239.5, {}};

Eigen::Isometry3d testPose() {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitY())).toRotationMatrix();
  p.translation() = Eigen::Vector3d(0.05, -0.02, 0.6);
  return p;
}

// Nodes on random points of a 10 cm cube with random normals, and their Jacobians.
std::vector<track::NodeMeasurement> randomNodes(std::mt19937& rng, int count, const Vector6d& truth, double noise) {
  std::uniform_real_distribution<double> coordinate(-0.05, 0.05), angle(0, 2 * M_PI);
  std::normal_distribution<double> gauss(0, noise);
  std::vector<track::NodeMeasurement> nodes(static_cast<std::size_t>(count));
  for (auto& n : nodes) {
    const double a = angle(rng);
    n.jacobian = track::nodeJacobian(kCamera, testPose(), {coordinate(rng), coordinate(rng), coordinate(rng)},
                                     {std::cos(a), std::sin(a)}, track::MotionFrame::Object);
    n.distances[0] = n.jacobian.dot(truth) + gauss(rng);
    n.hypotheses = 1;
  }
  return nodes;
}

// The twelve edges of a 10 cm cube centred on the origin.
std::vector<render::ModelEdge> cubeEdges() {
  std::vector<render::ModelEdge> edges;
  for (int corner = 0; corner < 8; ++corner)
    for (int axis = 0; axis < 3; ++axis) {
      if (corner & (1 << axis)) continue;
      const auto at = [](int c) { return Eigen::Vector3f(c & 1 ? 0.05f : -0.05f, c & 2 ? 0.05f : -0.05f, c & 4 ? 0.05f : -0.05f); };
      render::ModelEdge e;
      e.a = at(corner), e.b = at(corner | (1 << axis));
      edges.push_back(e);
    }
  return edges;
}

// Distance of pixel p from the line through the projections of a and b.
double offLine(const Eigen::Isometry3d& pose, const render::ModelEdge& e, const Eigen::Vector2d& p) {
  const Eigen::Vector2d a = geometry::project(kCamera, pose, e.a.cast<double>()), b = geometry::project(kCamera, pose, e.b.cast<double>());
  const Eigen::Vector2d along = (b - a).normalized();
  return std::abs(along.x() * (p - a).y() - along.y() * (p - a).x());
}

}  // namespace

TEST_CASE("control nodes lie on the projected edges, and reprojection moves them with the pose", "[track]") {
  const std::vector<render::ModelEdge> edges = cubeEdges();
  REQUIRE(edges.size() == 12);
  track::NodeOptions options;
  options.spacing = 6;
  std::vector<track::ControlNode> nodes;
  track::placeNodes(kCamera, edges, testPose(), 0, options, nodes);
  REQUIRE(nodes.size() > 60);
  for (const auto& n : nodes) {
    const render::ModelEdge& e = edges[std::size_t(n.edge)];
    CHECK(offLine(testPose(), e, n.pixel) < 1e-9);
    CHECK((geometry::project(kCamera, testPose(), n.point) - n.pixel).norm() < 1e-9);
    CHECK(std::abs(n.normal.norm() - 1) < 1e-12);
    CHECK(n.direction.isApprox((e.b - e.a).cast<double>().normalized()));
    CHECK(std::abs(n.depth - (testPose() * n.point).z()) < 1e-12);
  }
  // Neighbours along an edge are one spacing apart in the image.
  for (std::size_t i = 1; i < nodes.size(); ++i)
    if (nodes[i].edge == nodes[i - 1].edge) CHECK(std::abs((nodes[i].pixel - nodes[i - 1].pixel).norm() - options.spacing) < 1.0);

  // A few millimetres and a degree later, as between two outer iterations.
  Eigen::Isometry3d moved = testPose();
  moved.translate(Eigen::Vector3d(0.004, -0.003, 0.002));
  moved.rotate(Eigen::AngleAxisd(0.02, Eigen::Vector3d(1, 2, 3).normalized()));
  std::vector<track::ControlNode> at_moved = nodes;
  track::reprojectNodes(kCamera, {moved}, options, at_moved);
  REQUIRE(at_moved.size() == nodes.size());
  std::vector<track::ControlNode> placed;  // fresh nodes at the moved pose: their normals, edge by edge
  track::placeNodes(kCamera, edges, moved, 0, options, placed);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const track::ControlNode& n = at_moved[i];
    CHECK(n.point == nodes[i].point);
    CHECK((geometry::project(kCamera, moved, n.point) - n.pixel).norm() < 1e-9);
    CHECK(std::abs(n.depth - (moved * n.point).z()) < 1e-12);
    CHECK(offLine(moved, edges[std::size_t(n.edge)], n.pixel) < 1e-9);
    for (const auto& p : placed)
      if (p.edge == n.edge) CHECK((p.normal - n.normal).norm() < 1e-9);  // the same normal, sign included
  }

  // Nodes that leave the image or pass behind the camera are dropped.
  Eigen::Isometry3d aside = testPose();
  aside.translation().x() += 0.3;  // the right part of the cube leaves the image
  std::vector<track::ControlNode> partly = nodes;
  track::reprojectNodes(kCamera, {aside}, options, partly);
  CHECK(partly.size() < nodes.size());
  CHECK(!partly.empty());
  for (const auto& n : partly) CHECK(n.pixel.x() <= kCamera.width - 1 - options.margin);
  Eigen::Isometry3d behind = testPose();
  behind.translation().z() = -1;
  std::vector<track::ControlNode> none = nodes;
  track::reprojectNodes(kCamera, {behind}, options, none);
  CHECK(none.empty());
}

TEST_CASE("node Jacobians match finite differences for object and camera motions", "[track]") {
  const Eigen::Isometry3d pose = testPose();
  const Eigen::Vector3d point(0.03, -0.04, 0.05);
  const Eigen::Vector2d normal = Eigen::Vector2d(0.6, -0.8);
  for (const auto frame : {track::MotionFrame::Object, track::MotionFrame::Camera}) {
    const Vector6d analytic = track::nodeJacobian(kCamera, pose, point, normal, frame);
    for (int i = 0; i < 6; ++i) {
      const double h = 1e-6;
      Vector6d step = Vector6d::Zero();
      step[i] = h;
      const auto along = [&](const Vector6d& mu) {
        return normal.dot(geometry::project(kCamera, track::applyMotion(pose, mu, frame), point));
      };
      const double numeric = (along(step) - along(-step)) / (2 * h);
      INFO("generator " << i);
      CHECK(analytic[i] == Approx(numeric).epsilon(1e-5).margin(1e-6));
    }
  }
}

TEST_CASE("IRLS ignores 30 % outliers and picks the right hypotheses", "[track]") {
  std::mt19937 rng(17);
  Vector6d truth;
  truth << 0.002, -0.001, 0.003, 0.004, -0.002, 0.001;
  const double noise = 0.3;
  auto nodes = randomNodes(rng, 300, truth, noise);
  // The inlier-only least-squares error is the noise level to meet.
  const track::IrlsResult clean = track::solveIrls(nodes);
  REQUIRE(clean.solved);
  const double noise_level = (clean.motion - truth).norm();
  std::uniform_real_distribution<double> wild(-12, 12);
  for (std::size_t i = 0; i < nodes.size(); i += 10)
    for (std::size_t k = i; k < i + 3; ++k) nodes[k].distances[0] = wild(rng);  // 30 % outliers
  track::IrlsOptions ols_only;
  ols_only.max_iterations = 0;
  const double ols_error = (track::solveIrls(nodes, ols_only).motion - truth).norm();
  const track::IrlsResult robust = track::solveIrls(nodes);
  REQUIRE(robust.solved);
  const double robust_error = (robust.motion - truth).norm();
  INFO("noise level " << noise_level << ", OLS with outliers " << ols_error << ", IRLS " << robust_error);
  CHECK(robust_error < 2 * noise_level + 1e-4);
  CHECK(ols_error > 5 * robust_error);
  // Outliers get low weights.
  double outlier_weight = 0, inlier_weight = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) (i % 10 < 3 ? outlier_weight : inlier_weight) += robust.weights[i];
  CHECK(outlier_weight / 90 < 0.2);
  CHECK(inlier_weight / 210 > 0.7);

  // Competing hypotheses: the true edge is one of up to four, in random order.
  auto multi = randomNodes(rng, 300, truth, noise);
  std::uniform_int_distribution<int> count(1, 4), slot(0, 3);
  for (auto& n : multi) {
    const double real = n.distances[0];
    n.hypotheses = count(rng);
    for (int k = 0; k < n.hypotheses; ++k) n.distances[std::size_t(k)] = wild(rng);
    n.distances[std::size_t(slot(rng) % n.hypotheses)] = real;
  }
  const track::IrlsResult picked = track::solveIrls(multi);
  REQUIRE(picked.solved);
  INFO("multi-hypothesis error " << (picked.motion - truth).norm());
  CHECK((picked.motion - truth).norm() < 3 * noise_level + 1e-4);
}

TEST_CASE("confidence is high for a clean fit and drops with unmatched nodes", "[track]") {
  std::mt19937 rng(3);
  const Vector6d truth = Vector6d::Constant(0.001);
  auto nodes = randomNodes(rng, 200, truth, 0.2);
  const double full = track::fitConfidence(track::solveIrls(nodes));
  CHECK(full > 0.8);
  for (std::size_t i = 0; i < nodes.size(); i += 2) nodes[i].hypotheses = 0;  // half the nodes find no edge
  const double half = track::fitConfidence(track::solveIrls(nodes));
  CHECK(half == Approx(full / 2).margin(0.08));
  std::vector<track::NodeMeasurement> none(50);
  CHECK(track::fitConfidence(track::solveIrls(none)) == 0);
  CHECK_FALSE(track::solveIrls(none).solved);
}

TEST_CASE("the pose filter conserves a constant-velocity motion, for objects and cameras", "[track]") {
  Vector6d velocity;
  velocity << 0.05, -0.02, 0.01, 0.2, -0.1, 0.3;  // per second
  for (const auto frame : {track::MotionFrame::Object, track::MotionFrame::Camera}) {
    track::PoseFilter filter({frame, 1e-3});
    const double dt = 1.0 / 30;
    // The true motion in the filter's own frame: cam_T_obj = E0 exp(v t), or its inverse.
    auto truth = [&](double t) {
      const Eigen::Isometry3d e = testPose().inverse() * geometry::expSE3(velocity * t);
      return frame == track::MotionFrame::Object ? Eigen::Isometry3d(testPose() * geometry::expSE3(velocity * t))
                                                 : Eigen::Isometry3d(e.inverse());
    };
    filter.reset(truth(0));
    const geometry::Matrix6d r = 1e-8 * geometry::Matrix6d::Identity();
    for (int i = 1; i <= 60; ++i) {
      filter.predict(dt);
      filter.update(truth(i * dt), r);
    }
    INFO((frame == track::MotionFrame::Object ? "object" : "camera"));
    CHECK((filter.twist() - velocity).norm() < 1e-3);
    filter.predict(dt);  // the prediction alone lands on the next true pose
    const Eigen::Isometry3d next = truth(61 * dt);
    CHECK((filter.pose().translation() - next.translation()).norm() < 1e-5);
    CHECK(Eigen::AngleAxisd(filter.pose().linear().transpose() * next.linear()).angle() < 1e-4);
  }
}

TEST_CASE("tracker configuration files: the shipped defaults, overrides and refusals", "[track][inputs]") {
  const track::TrackerConfig builtin;
  const track::TrackerConfig shipped = track::loadTrackerConfig(std::string(SENSABLE_SOURCE_DIR) + "/tools/tracker_defaults.yaml");
  CHECK(shipped.outer_iterations == builtin.outer_iterations);
  CHECK(shipped.nodes.spacing == builtin.nodes.spacing);
  CHECK(shipped.search.cutoff == builtin.search.cutoff);
  CHECK(shipped.search.subpixel == builtin.search.subpixel);
  CHECK(shipped.gpu_timestamps == builtin.gpu_timestamps);
  CHECK(shipped.irls.tolerance == builtin.irls.tolerance);
  CHECK(shipped.filter.process_noise == builtin.filter.process_noise);
  CHECK(shipped.lost_below == builtin.lost_below);
  CHECK(shipped.roi_margin == builtin.roi_margin);
  CHECK(shipped.nodes.raycast_triangles == builtin.nodes.raycast_triangles);
  CHECK(shipped.hysteresis_rounds == builtin.hysteresis_rounds);
  const auto write = [](const std::string& name, const std::string& text) {
    const std::string path = (std::filesystem::temp_directory_path() / name).string();
    std::ofstream(path) << text;
    return path;
  };
  const auto custom = track::loadTrackerConfig(write("tracker_custom.yaml", "tracker:\n  nodes: {spacing: 6}\n  filter: {moving_camera: true}\n"));
  CHECK(custom.nodes.spacing == 6);
  CHECK(custom.filter.frame == track::MotionFrame::Camera);
  CHECK(custom.search.cutoff == builtin.search.cutoff);  // untouched keys keep their values
  CHECK(track::loadTrackerConfig(write("tracker_rounds.yaml", "tracker:\n  canny: {hysteresis_rounds: 3}\n")).hysteresis_rounds == 3);
  CHECK_THROWS_WITH(track::loadTrackerConfig(write("tracker_typo.yaml", "tracker:\n  nodes: {spacng: 6}\n")),
                    Catch::Contains("tracker_typo.yaml") && Catch::Contains("tracker.nodes.spacng") && Catch::Contains("not a tracker setting"));
  CHECK_THROWS_WITH(track::loadTrackerConfig(write("tracker_type.yaml", "tracker:\n  search: {cutoff: wide}\n")),
                    Catch::Contains("tracker.search.cutoff") && Catch::Contains("wrong type"));
  CHECK_THROWS_AS(track::loadTrackerConfig(write("tracker_broken.yaml", "tracker: [unclosed\n")), ParseError);
  // The same keys from text, as a benchmark suite's per-sequence overrides.
  const auto inline_config = track::parseTrackerConfig("tracker: {roi_margin: 3}", "suite.yaml: sequences[0].config", custom);
  CHECK(inline_config.roi_margin == 3);
  CHECK(inline_config.nodes.spacing == 6);  // the base's value
  CHECK(track::parseTrackerConfig("", "empty", custom).nodes.spacing == 6);
  CHECK_THROWS_WITH(track::parseTrackerConfig("tracker: {roi: 3}", "suite.yaml: sequences[0].config"),
                    Catch::Contains("suite.yaml: sequences[0].config: tracker.roi: is not a tracker setting"));
}
