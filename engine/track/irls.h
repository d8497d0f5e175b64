#pragma once
// Robust fitting of the motion vector (thesis Algorithm 1, §6.3-6.4): ordinary least
// squares over every hypothesis, then iteratively reweighted least squares with
// Tukey's biweight on the MAD-scaled residuals, each node contributing the hypothesis
// with the smallest Tukey cost (eq. 6.11); and the confidence of the fit (eq. 6.10).
#include <array>
#include <vector>

#include "engine/geometry/se3.h"

namespace sensable::track {

constexpr int kMaxHypotheses = 4;

struct NodeMeasurement {
  geometry::Vector6d jacobian = geometry::Vector6d::Zero();  // one row of J
  std::array<double, kMaxHypotheses> distances{};  // signed distances along the normal to the k nearest edges
  int hypotheses = 0;  // 0: no edge found (the node counts towards n but not the fit)
};

struct IrlsOptions {
  int max_iterations = 10;
  double tolerance = 1e-4;  // stop when the weighted residual RMS changes by less (pixels)
  // The thesis starts from least squares over every hypothesis with equal weights;
  // starting from each node's nearest one is less pulled by textured surfaces.
  bool start_from_all_hypotheses = false;
};

struct IrlsResult {
  bool solved = false;  // false when the matched nodes do not constrain all six motions
  geometry::Vector6d motion = geometry::Vector6d::Zero();
  std::vector<double> weights;  // per node: the weight of its chosen hypothesis, 0 if unmatched
  std::vector<int> chosen;      // per node: the chosen hypothesis, -1 if unmatched
  double mad = 0;               // median absolute deviation of the final residuals
  int iterations = 0;
  geometry::Matrix6d information = geometry::Matrix6d::Zero();  // J^T J over matched nodes: R = its inverse (eq. 6.20)
};

IrlsResult solveIrls(const std::vector<NodeMeasurement>& nodes, const IrlsOptions& options = {});

// Eq. 6.10: 0.9^MAD / (n max(weights)) * sum of the matched nodes' weights, in [0, 1],
// n counting every control node.
double fitConfidence(const IrlsResult& result);

// Tukey's biweight (1 - c^2)^2 for c < 1, else 0, with c = |r| 0.6745 / (4.685 MAD).
double tukeyWeight(double residual, double mad);

}  // namespace sensable::track
