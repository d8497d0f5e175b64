#include "engine/eval/feature_metrics.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"

namespace sensable::eval {
namespace {

Eigen::Vector2d apply(const Eigen::Matrix3d& h, double x, double y) {
  const Eigen::Vector3d p = h * Eigen::Vector3d(x, y, 1);
  return p.head<2>() / p.z();
}

// The homography's local scale at (x, y): the square root of its Jacobian's determinant.
double localScale(const Eigen::Matrix3d& h, double x, double y) {
  const double e = 0.5;
  const Eigen::Vector2d dx = apply(h, x + e, y) - apply(h, x - e, y), dy = apply(h, x, y + e) - apply(h, x, y - e);
  return std::sqrt(std::abs(dx.x() * dy.y() - dx.y() * dy.x())) / (2 * e);
}

bool inside(const Eigen::Vector2d& p, int w, int h) { return p.x() >= 0 && p.y() >= 0 && p.x() <= w - 1 && p.y() <= h - 1; }

}  // namespace

FeatureScores scoreFeatures(const std::vector<ScaledPoint>& a, const Eigen::MatrixXf& da, int wa, int ha, const std::vector<ScaledPoint>& b,
                            const Eigen::MatrixXf& db, int wb, int hb, const Eigen::Matrix3d& h, const FeatureMatchOptions& o) {
  if (Eigen::Index(a.size()) != da.rows() || Eigen::Index(b.size()) != db.rows() || (da.rows() && db.rows() && da.cols() != db.cols()))
    throw InputError("feature scores", "descriptors", "need one row per keypoint, of one length");
  const Eigen::Matrix3d h_inv = h.inverse();
  std::vector<int> common_a, common_b;
  std::vector<Eigen::Vector2d> mapped(a.size());
  std::vector<double> mapped_size(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    mapped[i] = apply(h, a[i].x, a[i].y);
    mapped_size[i] = a[i].size * localScale(h, a[i].x, a[i].y);
    if (inside(mapped[i], wb, hb)) common_a.push_back(int(i));
  }
  for (std::size_t j = 0; j < b.size(); ++j)
    if (inside(apply(h_inv, b[j].x, b[j].y), wa, ha)) common_b.push_back(int(j));
  auto corresponds = [&](int i, int j, double* distance) {
    const double d = (mapped[std::size_t(i)] - Eigen::Vector2d(b[std::size_t(j)].x, b[std::size_t(j)].y)).norm();
    const double ratio = mapped_size[std::size_t(i)] / std::max(1e-9, double(b[std::size_t(j)].size));
    if (distance) *distance = d;
    return d <= o.position_px && ratio <= o.scale_ratio && ratio >= 1 / o.scale_ratio;
  };
  // One-to-one correspondences, closest pairs first.
  std::vector<std::tuple<double, int, int>> pairs;
  for (int i : common_a)
    for (int j : common_b) {
      double d = 0;
      if (corresponds(i, j, &d)) pairs.emplace_back(d, i, j);
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> used_a(a.size()), used_b(b.size());
  FeatureScores s;
  for (const auto& [d, i, j] : pairs) {
    if (used_a[std::size_t(i)] || used_b[std::size_t(j)]) continue;
    used_a[std::size_t(i)] = used_b[std::size_t(j)] = true;
    ++s.correspondences;
  }
  // Each common keypoint of A matched to its nearest descriptor among B's common ones.
  for (int i : common_a) {
    int best = -1;
    float best_d = 0;
    for (int j : common_b) {
      const float d = (da.row(i) - db.row(j)).squaredNorm();
      if (best < 0 || d < best_d) best = j, best_d = d;
    }
    if (best >= 0 && corresponds(i, best, nullptr)) ++s.correct_matches;
  }
  s.common_a = int(common_a.size()), s.common_b = int(common_b.size());
  const int n = std::min(s.common_a, s.common_b);
  s.repeatability = n ? double(s.correspondences) / n : 0;
  s.matching_score = n ? double(s.correct_matches) / n : 0;
  return s;
}

}  // namespace sensable::eval
