#include "engine/eval/pose_metrics.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"

namespace sensable::eval {

double translationError(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& reference) {
  return (estimate.translation() - reference.translation()).norm();
}

double rotationErrorDeg(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& reference) {
  // The angle from the trace, clamped: acos is exact near 180 deg where AngleAxis is not.
  const double c = 0.5 * ((estimate.linear().transpose() * reference.linear()).trace() - 1);
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180 / M_PI;
}

double addError(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& reference, std::span<const Eigen::Vector3d> points) {
  if (points.empty()) return 0;
  double sum = 0;
  for (const Eigen::Vector3d& p : points) sum += (estimate * p - reference * p).norm();
  return sum / double(points.size());
}

double diameter(std::span<const Eigen::Vector3d> points) {
  constexpr std::size_t kMax = 4096;
  std::vector<Eigen::Vector3d> used;
  const std::size_t step = std::max<std::size_t>(1, (points.size() + kMax - 1) / kMax);
  for (std::size_t i = 0; i < points.size(); i += step) used.push_back(points[i]);
  double best = 0;
  for (std::size_t i = 0; i < used.size(); ++i)
    for (std::size_t j = i + 1; j < used.size(); ++j) best = std::max(best, (used[i] - used[j]).squaredNorm());
  return std::sqrt(best);
}

ErrorStats statsOf(std::span<const double> values) {
  ErrorStats s;
  if (values.empty()) return s;
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  s.median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  s.max = sorted.back();
  double sum = 0, square = 0;
  for (double v : sorted) sum += v, square += v * v;
  s.mean = sum / double(n);
  s.rms = std::sqrt(square / double(n));
  return s;
}

Accuracy compare(std::span<const TrackedPose> run, std::span<const std::optional<Eigen::Isometry3d>> reference,
                 const AccuracyOptions& options) {
  if (run.size() != reference.size())
    throw InputError("accuracy", "reference", std::to_string(reference.size()) + " poses for " + std::to_string(run.size()) + " frames");
  if (!(options.auc_max_fraction > 0)) throw InputError("accuracy", "auc_max_fraction", "must be positive");
  Accuracy a;
  int within_5 = 0, within_2 = 0;
  for (std::size_t i = 0; i < run.size(); ++i) {
    if (run[i].lost && (i == 0 || !run[i - 1].lost)) ++a.losses;
    if (!reference[i]) continue;
    ++a.frames;
    if (!run[i].posed) {
      ++a.unposed;
      continue;
    }
    const double t = translationError(run[i].cam_T_obj, *reference[i]), r = rotationErrorDeg(run[i].cam_T_obj, *reference[i]);
    a.translation_mm.push_back(1000 * t);
    a.rotation_deg.push_back(r);
    within_5 += t < 0.05 && r < 5;
    within_2 += t < 0.02 && r < 2;
    if (!options.model_points.empty()) a.add_mm.push_back(1000 * addError(run[i].cam_T_obj, *reference[i], options.model_points));
  }
  a.translation = statsOf(a.translation_mm);
  a.rotation = statsOf(a.rotation_deg);
  if (a.frames > 0) {
    a.success_5cm_5deg = double(within_5) / double(a.frames);
    a.success_2cm_2deg = double(within_2) / double(a.frames);
  }
  if (!options.model_points.empty() && a.frames > 0) {
    // The success curve's integral in closed form: each frame adds the part of the
    // range above its error.
    const double range_mm = 1000 * options.auc_max_fraction * diameter(options.model_points);
    double area = 0;
    for (double e : a.add_mm) area += range_mm > 0 ? std::max(0.0, 1 - e / range_mm) : (e == 0 ? 1.0 : 0.0);
    a.auc = area / double(a.frames);
  }
  return a;
}

}  // namespace sensable::eval
