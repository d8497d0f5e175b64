#include "engine/track/irls.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

namespace sensable::track {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

double medianAbsoluteDeviation(const std::vector<double>& r) {
  const double m = median(r);
  std::vector<double> deviation(r.size());
  std::transform(r.begin(), r.end(), deviation.begin(), [m](double x) { return std::abs(x - m); });
  return median(deviation);
}

// Solves sum w J J^T mu = sum w d J; false when the system is (nearly) singular.
bool weightedSolve(const geometry::Matrix6d& a, const geometry::Vector6d& b, geometry::Vector6d& mu) {
  const Eigen::LDLT<geometry::Matrix6d> ldlt(a);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12 * std::max(1.0, ldlt.vectorD().maxCoeff())))
    return false;
  mu = ldlt.solve(b);
  return mu.allFinite();
}

}  // namespace

double tukeyWeight(double residual, double mad) {
  if (mad <= 0) return 1.0;
  const double c = std::abs(residual) * 0.6745 / (4.685 * mad);
  return c < 1 ? (1 - c * c) * (1 - c * c) : 0.0;
}

IrlsResult solveIrls(const std::vector<NodeMeasurement>& nodes, const IrlsOptions& options) {
  IrlsResult out;
  out.weights.assign(nodes.size(), 0.0);
  out.chosen.assign(nodes.size(), -1);
  // Ordinary least squares over every hypothesis of every node, equally weighted.
  geometry::Matrix6d a = geometry::Matrix6d::Zero();
  geometry::Vector6d b = geometry::Vector6d::Zero();
  for (const NodeMeasurement& n : nodes) {
    if (n.hypotheses <= 0) continue;
    const geometry::Matrix6d jj = n.jacobian * n.jacobian.transpose();
    out.information += jj;
    if (options.start_from_all_hypotheses) {
      for (int k = 0; k < n.hypotheses; ++k) {
        a += jj;
        b += n.distances[std::size_t(k)] * n.jacobian;
      }
    } else {  // the nearest hypothesis, the first the search recorded
      a += jj;
      b += n.distances[0] * n.jacobian;
    }
  }
  if (!weightedSolve(a, b, out.motion)) return out;
  out.solved = true;
  double previous_rms = -1;
  std::vector<double> residuals;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    // Each node's residual is that of its closest hypothesis: the smallest |r| has the
    // smallest Tukey cost whatever the scale.
    residuals.clear();
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const NodeMeasurement& n = nodes[i];
      if (n.hypotheses <= 0) continue;
      const double predicted = n.jacobian.dot(out.motion);
      int best = 0;
      for (int k = 1; k < n.hypotheses; ++k)
        if (std::abs(n.distances[std::size_t(k)] - predicted) < std::abs(n.distances[std::size_t(best)] - predicted)) best = k;
      out.chosen[i] = best;
      residuals.push_back(n.distances[std::size_t(best)] - predicted);
    }
    out.mad = medianAbsoluteDeviation(residuals);
    a.setZero();
    b.setZero();
    double weighted_square = 0, weight_sum = 0;
    std::size_t r = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const NodeMeasurement& n = nodes[i];
      if (n.hypotheses <= 0) continue;
      const double w = tukeyWeight(residuals[r], out.mad);
      weighted_square += w * residuals[r] * residuals[r];
      weight_sum += w;
      ++r;
      out.weights[i] = w;
      a += w * n.jacobian * n.jacobian.transpose();
      b += w * n.distances[std::size_t(out.chosen[i])] * n.jacobian;
    }
    out.iterations = iteration + 1;
    geometry::Vector6d next;
    if (!weightedSolve(a, b, next)) break;  // keep the last solvable estimate
    out.motion = next;
    const double rms = weight_sum > 0 ? std::sqrt(weighted_square / weight_sum) : 0;
    if (previous_rms >= 0 && std::abs(rms - previous_rms) < options.tolerance) break;
    previous_rms = rms;
  }
  return out;
}

double fitConfidence(const IrlsResult& result) {
  if (result.weights.empty()) return 0;
  const double max_weight = *std::max_element(result.weights.begin(), result.weights.end());
  if (max_weight <= 0) return 0;
  double sum = 0;
  for (double w : result.weights) sum += w;
  return std::clamp(std::pow(0.9, result.mad) * sum / (double(result.weights.size()) * max_weight), 0.0, 1.0);
}

}  // namespace sensable::track
