#pragma once
// Accuracy of a tracker's poses against a reference, which is the ground truth or a
// baseline's poses:
// - per-frame translation error (mm) and rotation error (degrees), with their mean,
//   median, RMS and maximum;
// - success rates at the RBOT thresholds (5 cm and 5 deg, 2 cm and 2 deg);
// - the number of tracking losses;
// - the OPT benchmark's AUC of the ADD error (Wu et al. 2017).
#include <Eigen/Geometry>

#include <optional>
#include <span>
#include <vector>

namespace sensable::eval {

// Distance between the two translations, metres.
double translationError(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& reference);
// Angle of the relative rotation, degrees (0 to 180).
double rotationErrorDeg(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& reference);
// ADD: the mean distance between the model points placed by each pose, metres.
double addError(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& reference, std::span<const Eigen::Vector3d> points);
// The largest distance between two of the points (the OPT "diameter"). More than
// 4096 points are thinned evenly to 4096 first, which can only shorten it a little.
double diameter(std::span<const Eigen::Vector3d> points);

struct ErrorStats {
  double mean = 0, median = 0, rms = 0, max = 0;
};
ErrorStats statsOf(std::span<const double> values);  // all zero when empty

// One frame of a run, as the tracker reported it.
struct TrackedPose {
  Eigen::Isometry3d cam_T_obj = Eigen::Isometry3d::Identity();
  bool lost = false;
  bool posed = true;  // false: no pose at all, as for an object not yet found by initialisation
};

struct AccuracyOptions {
  std::vector<Eigen::Vector3d> model_points;  // for ADD and the AUC; none: no AUC
  double auc_max_fraction = 0.2;               // AUC thresholds run from 0 to this fraction of the diameter
};

struct Accuracy {
  std::size_t frames = 0;    // frames with a reference
  std::size_t unposed = 0;   // of those, frames the run gave no pose for: failures, left out of the errors
  std::vector<double> translation_mm, rotation_deg, add_mm;  // per posed frame (add_mm empty without model points)
  ErrorStats translation, rotation;  // mm and degrees
  double success_5cm_5deg = 0, success_2cm_2deg = 0;  // fractions of the frames with a reference
  int losses = 0;  // times the track went from not lost to lost, over all frames
  // Area under the curve of the fraction of frames whose ADD is below a threshold, as
  // the threshold runs from 0 to auc_max_fraction x diameter, divided by that range:
  // 1 for perfect poses, 0 when every ADD exceeds the range; frames without a pose
  // count as 0. Absent without points.
  std::optional<double> auc;
};

// Compares frame by frame; reference[i] empty means frame i has none. The two must
// be as long as each other (InputError otherwise).
Accuracy compare(std::span<const TrackedPose> run, std::span<const std::optional<Eigen::Isometry3d>> reference,
                 const AccuracyOptions& options = {});

}  // namespace sensable::eval
