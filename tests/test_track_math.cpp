// The tracker's CPU side: node Jacobians against finite differences, IRLS with Tukey
// weights under outliers and competing hypotheses, the confidence measure, and the
// constant-velocity EKF on SE(3).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <random>

#include "engine/geometry/projection.h"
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

}  // namespace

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
  const auto write = [](const std::string& name, const std::string& text) {
    const std::string path = (std::filesystem::temp_directory_path() / name).string();
    std::ofstream(path) << text;
    return path;
  };
  const auto custom = track::loadTrackerConfig(write("tracker_custom.yaml", "tracker:\n  nodes: {spacing: 6}\n  filter: {moving_camera: true}\n"));
  CHECK(custom.nodes.spacing == 6);
  CHECK(custom.filter.frame == track::MotionFrame::Camera);
  CHECK(custom.search.cutoff == builtin.search.cutoff);  // untouched keys keep their values
  CHECK_THROWS_WITH(track::loadTrackerConfig(write("tracker_typo.yaml", "tracker:\n  nodes: {spacng: 6}\n")),
                    Catch::Contains("tracker_typo.yaml") && Catch::Contains("tracker.nodes.spacng") && Catch::Contains("not a tracker setting"));
  CHECK_THROWS_WITH(track::loadTrackerConfig(write("tracker_type.yaml", "tracker:\n  search: {cutoff: wide}\n")),
                    Catch::Contains("tracker.search.cutoff") && Catch::Contains("wrong type"));
  CHECK_THROWS_AS(track::loadTrackerConfig(write("tracker_broken.yaml", "tracker: [unclosed\n")), ParseError);
}
