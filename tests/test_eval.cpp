// Accuracy metrics on hand-made pose pairs, and the reference-pose readers.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/core/error.h"
#include "engine/eval/pose_metrics.h"
#include "engine/eval/reference_poses.h"
#include "tests/support/files.h"

using namespace sensable;

namespace {

Eigen::Isometry3d referencePose() {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(0.1, -0.05, 0.8);
  return p;
}

// The reference moved by `mm` millimetres along x and turned by `deg` about an axis.
Eigen::Isometry3d offset(const Eigen::Isometry3d& reference, double mm, double deg) {
  Eigen::Isometry3d p = reference;
  p.translation() += Eigen::Vector3d(mm / 1000, 0, 0);
  p.linear() = p.linear() * Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d(0.3, 0.4, 1).normalized()).toRotationMatrix();
  return p;
}

}  // namespace

TEST_CASE("pose errors, their statistics, success rates, losses and the ADD AUC on known offsets", "[eval]") {
  const Eigen::Isometry3d ref = referencePose();
  CHECK(1000 * eval::translationError(offset(ref, 10, 1), ref) == Approx(10).epsilon(1e-9));
  CHECK(eval::rotationErrorDeg(offset(ref, 10, 1), ref) == Approx(1).epsilon(1e-6));
  CHECK(eval::rotationErrorDeg(offset(ref, 0, 180), ref) == Approx(180).epsilon(1e-9));
  CHECK(eval::rotationErrorDeg(ref, ref) == 0);

  // Four frames 10, 20, 30 and 40 mm off and 1, 1.5, 3 and 6 degrees, one without a
  // reference, and the track lost twice.
  const std::vector<double> mm{10, 20, 30, 40, 0}, deg{1, 1.5, 3, 6, 0};
  const std::vector<bool> lost{false, true, true, false, true};
  std::vector<eval::TrackedPose> run;
  std::vector<std::optional<Eigen::Isometry3d>> reference;
  for (std::size_t i = 0; i < mm.size(); ++i) {
    run.push_back({offset(ref, mm[i], deg[i]), lost[i]});
    reference.push_back(i < 4 ? std::optional(ref) : std::nullopt);
  }
  eval::AccuracyOptions options;
  options.model_points = {{-0.05, 0, 0}, {0.05, 0, 0}};  // diameter 0.1 m: AUC range 20 mm
  const eval::Accuracy a = eval::compare(run, reference, options);
  CHECK(a.frames == 4);
  CHECK(a.translation.mean == Approx(25));
  CHECK(a.translation.median == Approx(25));
  CHECK(a.translation.rms == Approx(std::sqrt(750.0)));
  CHECK(a.translation.max == Approx(40));
  CHECK(a.rotation.median == Approx(2.25));
  CHECK(a.rotation.max == Approx(6));
  CHECK(a.success_5cm_5deg == Approx(0.75));  // the 6-degree frame fails
  CHECK(a.success_2cm_2deg == Approx(0.25));  // 20 mm is not under 2 cm
  CHECK(a.losses == 2);
  REQUIRE(a.add_mm.size() == 4);
  REQUIRE(a.auc.has_value());
  // The AUC is the mean over frames of max(0, 1 - ADD / 20 mm).
  double expected = 0;
  for (double e : a.add_mm) expected += std::max(0.0, 1 - e / 20);
  CHECK(*a.auc == Approx(expected / 4));
  CHECK(*a.auc > 0);
  CHECK(*a.auc < 0.5);

  // A pure translation moves every model point by the same amount.
  CHECK(1000 * eval::addError(offset(ref, 7, 0), ref, options.model_points) == Approx(7));
  CHECK(eval::diameter(options.model_points) == Approx(0.1));
  // Perfect poses score 1.
  std::vector<eval::TrackedPose> perfect{{ref, false}, {ref, false}};
  const std::vector<std::optional<Eigen::Isometry3d>> both{ref, ref};
  CHECK(*eval::compare(perfect, both, options).auc == Approx(1));
  CHECK_THROWS_WITH(eval::compare(perfect, reference, options), Catch::Contains("5 poses for 2 frames"));
  // A frame without a pose (the object not found yet) is a failure, not an error
  // measured from a meaningless pose.
  std::vector<eval::TrackedPose> late{{Eigen::Isometry3d::Identity(), true, false}, {ref, false}};
  const eval::Accuracy l = eval::compare(late, both, options);
  CHECK(l.frames == 2);
  CHECK(l.unposed == 1);
  CHECK(l.translation_mm.size() == 1);
  CHECK(l.translation.max == Approx(0).margin(1e-9));
  CHECK(l.success_5cm_5deg == Approx(0.5));
  CHECK(*l.auc == Approx(0.5));
  const eval::ErrorStats none = eval::statsOf({});
  CHECK(none.mean == 0);
  CHECK(none.max == 0);
}

TEST_CASE("reference poses load from per-frame matrices, TUM trajectories and --poses-out files", "[eval][inputs]") {
  const std::vector<double> times{0.0, 1 / 30.0, 2 / 30.0, 3 / 30.0};
  SECTION("TUM: nearest timestamp within the tolerance") {
    const std::string path = test::writeFile("gt.tum",
                                             "# timestamp tx ty tz qx qy qz qw\n"
                                             "0.0001 0.1 0 1 0 0 0 1\n"
                                             "0.0340 0.2 0 1 0 0 0.7071068 0.7071068\n"
                                             "0.0900 0.3 0 1 0 0 0 1\n");
    eval::ReferenceSpec spec{eval::PoseFormat::Tum, path};
    const auto poses = eval::loadReferencePoses(spec, times);
    REQUIRE(poses.size() == 4);
    REQUIRE(poses[0]);
    CHECK(poses[0]->translation().x() == Approx(0.1));
    REQUIRE(poses[1]);  // 0.0340 is 0.7 ms from 1/30
    CHECK(eval::rotationErrorDeg(*poses[1], Eigen::Isometry3d::Identity()) == Approx(90).epsilon(1e-5));
    CHECK(!poses[2]);   // 0.0900 is 23 ms from 2/30
    CHECK(!poses[3]);
    CHECK_THROWS_WITH(eval::loadReferencePoses({eval::PoseFormat::Tum, test::writeFile("short.tum", "0 1 2 3\n")}, times),
                      Catch::Contains("short.tum:1: expected 8 numbers"));
    CHECK_THROWS_WITH(eval::loadReferencePoses({eval::PoseFormat::Tum, test::writeFile("skew.tum", "0 0 0 1 0 0 0.5 0.5\n")}, times),
                      Catch::Contains("skew.tum:1: the quaternion is not of unit length"));
    CHECK_THROWS_WITH(eval::loadReferencePoses({eval::PoseFormat::Tum, test::writeFile("late.tum", "9 0 0 1 0 0 0 1\n")}, times),
                      Catch::Contains("cover none of the 4 frames"));
  }
  SECTION("--poses-out files, one object or several") {
    const std::string single = test::writeFile("single.poses",
                                               "0 0.1 0.2 0.3 0 0 0 1 0.9\n"
                                               "2 0.1 0.2 0.4 0 0 0 1 0.8\n");
    const auto poses = eval::loadReferencePoses({eval::PoseFormat::Poses, single}, times);
    CHECK(poses[0]);
    CHECK(!poses[1]);
    REQUIRE(poses[2]);
    CHECK(poses[2]->translation().z() == Approx(0.4));
    const std::string several = test::writeFile("several.poses",
                                                "0 0 0.1 0 1 0 0 0 1 0.9\n"
                                                "1 0 0.5 0 1 0 0 0 1 0.9\n"
                                                "1 1 0.6 0 1 0 0 0 1 0.9\n");
    eval::ReferenceSpec second{eval::PoseFormat::Poses, several};
    second.object = 1;
    const auto object1 = eval::loadReferencePoses(second, times);
    REQUIRE(object1[0]);
    CHECK(object1[0]->translation().x() == Approx(0.5));
    CHECK(object1[1]);
    CHECK_THROWS_WITH(eval::loadReferencePoses({eval::PoseFormat::Poses, test::writeFile("bad.poses", "0 0.1 x 0.3 0 0 0 1 0.9\n")}, times),
                      Catch::Contains("bad.poses:1: 'x' is not a number"));
    CHECK_THROWS_WITH(eval::loadReferencePoses({eval::PoseFormat::Poses, test::tempDir() + "/absent.poses"}, times),
                      Catch::Contains("absent.poses: reference poses: cannot be opened"));
  }
  SECTION("one matrix file per frame") {
    test::writeFile("gt_0010.txt", "1 0 0 0.1\n0 1 0 0\n0 0 1 1\n0 0 0 1\n");
    test::writeFile("gt_0011.txt", "0.1 0 0 0 0 0\n");  // ViSP .pos
    eval::ReferenceSpec spec{eval::PoseFormat::Matrices, test::tempDir() + "/gt_%04d.txt"};
    spec.first_index = 10;
    const auto poses = eval::loadReferencePoses(spec, times);
    REQUIRE(poses[0]);
    CHECK(poses[0]->translation().z() == Approx(1));
    REQUIRE(poses[1]);
    CHECK(poses[1]->translation().x() == Approx(0.1));
    CHECK(!poses[2]);
    spec.path = test::tempDir() + "/gt.txt";
    CHECK_THROWS_WITH(eval::loadReferencePoses(spec, times), Catch::Contains("exactly one integer conversion"));
  }
  SECTION("render-sequence ground truth, by object name") {
    const std::string path = test::writeFile("ground_truth.csv",
                                             "frame,time,object,tx,ty,tz,qx,qy,qz,qw\n"
                                             "0,0,stairs,0.1,0.2,1.5,0,0,0,1\n"
                                             "0,0,box,0.3,0.2,1.5,0,0,0,1\n"
                                             "1,0.0333,stairs,0.1,0.2,1.6,0,0,0,1\n");
    eval::ReferenceSpec spec{eval::PoseFormat::SequenceCsv, path};
    spec.object_name = "stairs";
    const auto stairs = eval::loadReferencePoses(spec, times);
    REQUIRE(stairs[1]);
    CHECK(stairs[1]->translation().z() == Approx(1.6));
    CHECK(!stairs[2]);
    spec.object_name = "box";
    CHECK(eval::loadReferencePoses(spec, times)[0]->translation().x() == Approx(0.3));
    spec.path = test::writeFile("short.csv", "frame,time,object,tx\n0,0,box,1\n");
    CHECK_THROWS_WITH(eval::loadReferencePoses(spec, times), Catch::Contains("short.csv:2: expected frame,time,object"));
  }
  CHECK(eval::poseFormatNamed("tum", "suite.yaml") == eval::PoseFormat::Tum);
  CHECK_THROWS_WITH(eval::poseFormatNamed("csv", "suite.yaml"), Catch::Contains("suite.yaml: format: 'csv' is not one of"));
}
