#include "planners/footstep/swing.h"

#include <algorithm>
#include <cmath>

namespace sensable::planners {
namespace {

// Fritsch-Carlson tangents of one coordinate at the knots' parameters t.
std::vector<double> monotoneTangents(const std::vector<double>& t, const std::vector<double>& v) {
  const std::size_t n = t.size();
  std::vector<double> slope(n - 1), m(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) slope[i] = (v[i + 1] - v[i]) / (t[i + 1] - t[i]);
  m[0] = slope[0], m[n - 1] = slope[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i) m[i] = slope[i - 1] * slope[i] <= 0 ? 0.0 : (slope[i - 1] + slope[i]) / 2;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (slope[i] == 0) {
      m[i] = m[i + 1] = 0;
      continue;
    }
    const double a = m[i] / slope[i], b = m[i + 1] / slope[i];
    const double r = a * a + b * b;
    if (r > 9) {  // keep (a, b) inside the circle of radius 3: no overshoot
      const double k = 3 / std::sqrt(r);
      m[i] = k * a * slope[i], m[i + 1] = k * b * slope[i];
    }
  }
  return m;
}

}  // namespace

std::vector<Eigen::Vector3d> swingKnots(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double apex) {
  const double top = std::max({apex, a.z(), b.z()});
  return {a, {a.x(), a.y(), top}, {b.x(), b.y(), top}, b};
}

Eigen::Vector3d swingPoint(const std::vector<Eigen::Vector3d>& knots, double s) {
  std::vector<double> t{0};
  for (std::size_t i = 1; i < knots.size(); ++i) t.push_back(t.back() + std::max((knots[i] - knots[i - 1]).norm(), 1e-9));
  const double u = std::clamp(s, 0.0, 1.0) * t.back();
  std::size_t k = 0;
  while (k + 2 < knots.size() && u > t[k + 1]) ++k;
  const double h = t[k + 1] - t[k], x = (u - t[k]) / h;
  const double h00 = 2 * x * x * x - 3 * x * x + 1, h10 = x * x * x - 2 * x * x + x;
  const double h01 = -2 * x * x * x + 3 * x * x, h11 = x * x * x - x * x;
  Eigen::Vector3d out;
  for (int c = 0; c < 3; ++c) {
    std::vector<double> v;
    for (const auto& p : knots) v.push_back(p[c]);
    const std::vector<double> m = monotoneTangents(t, v);
    out[c] = h00 * v[k] + h10 * h * m[k] + h01 * v[k + 1] + h11 * h * m[k + 1];
  }
  return out;
}

double swingTurn(const std::vector<Eigen::Vector3d>& knots, double s) {
  // The turn spans the stretch from the second knot to the third (across, at the
  // apex); a turn in place, where they coincide, happens at the apex.
  std::vector<double> t{0};
  for (std::size_t i = 1; i < knots.size(); ++i) t.push_back(t.back() + std::max((knots[i] - knots[i - 1]).norm(), 1e-9));
  const double u = std::clamp(s, 0.0, 1.0) * t.back(), t1 = t[1], t2 = t[t.size() - 2];
  if (t2 - t1 < 1e-6) return u < t1 ? 0.0 : 1.0;
  return std::clamp((u - t1) / (t2 - t1), 0.0, 1.0);
}

}  // namespace sensable::planners
