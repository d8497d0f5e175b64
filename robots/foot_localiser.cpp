#include "robots/foot_localiser.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/error.h"

namespace sensable::robots {

std::vector<Extremum> extrema(const std::vector<SwaySample>& s, double min_separation) {
  std::vector<Extremum> found;
  std::vector<double> size;  // how far each stands out from its neighbours
  for (std::size_t i = 1; i + 1 < s.size(); ++i) {
    const double a = s[i - 1].value, b = s[i].value, c = s[i + 1].value;
    const bool peak = b > a && b >= c, trough = b < a && b <= c;
    if (!peak && !trough) continue;
    // The vertex of the parabola through the three samples (uniform spacing assumed
    // locally: the middle spacing).
    const double h = (s[i + 1].time - s[i - 1].time) / 2;
    const double denominator = a - 2 * b + c;
    const double shift = std::abs(denominator) > 1e-15 ? 0.5 * (a - c) / denominator : 0.0;
    found.push_back({s[i].time + std::clamp(shift, -1.0, 1.0) * h, peak});
    size.push_back(std::abs(b - (a + c) / 2));
  }
  // Of extrema closer than min_separation, the one that stands out most stays.
  std::vector<Extremum> kept;
  for (std::size_t i = 0; i < found.size(); ++i) {
    bool strongest = true;
    for (std::size_t j = 0; j < found.size() && strongest; ++j)
      if (j != i && std::abs(found[j].time - found[i].time) < min_separation && (size[j] > size[i] || (size[j] == size[i] && j < i)))
        strongest = false;
    if (strongest) kept.push_back(found[i]);
  }
  return kept;
}

std::vector<SwaySample> detrended(const std::vector<SwaySample>& s, double window) {
  std::vector<SwaySample> out;
  out.reserve(s.size());
  std::size_t lo = 0, hi = 0;
  double sum = 0;
  for (const SwaySample& c : s) {
    while (hi < s.size() && s[hi].time <= c.time + window / 2) sum += s[hi++].value;
    while (lo < hi && s[lo].time < c.time - window / 2) sum -= s[lo++].value;
    out.push_back({c.time, c.value - sum / double(hi - lo)});
  }
  return out;
}

std::optional<double> swayDelay(const std::vector<SwaySample>& early, const std::vector<SwaySample>& late, double max_delay,
                                double min_separation) {
  const std::vector<Extremum> a = extrema(early, min_separation), b = extrema(late, min_separation);
  std::vector<double> delays;
  for (const Extremum& e : b) {
    const Extremum* match = nullptr;
    for (const Extremum& k : a)
      if (k.peak == e.peak && k.time <= e.time && e.time - k.time <= max_delay) match = &k;  // the last one before it
    if (match) delays.push_back(e.time - match->time);
  }
  if (delays.empty()) return std::nullopt;
  std::nth_element(delays.begin(), delays.begin() + std::ptrdiff_t(delays.size() / 2), delays.end());
  const double coarse = delays[delays.size() / 2];
  // The extrema of a 30 Hz signal are placed to a few milliseconds; the whole shape
  // places it better: the shift within 30 ms of the extrema's that best lays `late`
  // on `early` (interpolated), a constant offset allowed.
  auto valueAt = [&](double t) -> std::optional<double> {
    if (early.empty() || t < early.front().time || t > early.back().time) return std::nullopt;
    const auto after = std::lower_bound(early.begin(), early.end(), t, [](const SwaySample& s, double v) { return s.time < v; });
    if (after == early.begin()) return after->value;
    const auto before = after - 1;
    const double u = (t - before->time) / (after->time - before->time);
    return (1 - u) * before->value + u * after->value;
  };
  double best = coarse, best_error = std::numeric_limits<double>::infinity();
  for (int ms = -30; ms <= 30; ++ms) {
    const double d = coarse + ms * 1e-3;
    if (d < 0 || d > max_delay) continue;
    double sum = 0, sum_sq = 0;
    int n = 0;
    for (const SwaySample& v : late)
      if (const auto k = valueAt(v.time - d)) {
        const double r = v.value - *k;
        sum += r, sum_sq += r * r, ++n;
      }
    if (n < 3) continue;
    const double error = sum_sq / n - (sum / n) * (sum / n);  // the residuals' variance
    if (error < best_error) best_error = error, best = d;
  }
  return best;
}

FootLocaliser::FootLocaliser(const FootLocaliserOptions& options) : options_(options) {
  if (!(options.history > 0) || !std::isfinite(options.history)) throw InputError("foot localiser", "history", "must be positive seconds");
  if (!(options.delay >= 0) || options.delay >= options.history) throw InputError("foot localiser", "delay", "must be in [0, history) seconds");
}

void FootLocaliser::addKinematics(double t, const Eigen::Isometry3d& cam_T_foot, long foot) {
  if (!history_.empty() && t <= history_.back().time) throw InputError("foot localiser", "kinematics", "times must increase");
  history_.push_back({t, cam_T_foot, foot});
  while (history_.size() > 2 && history_.front().time < t - options_.history) history_.pop_front();
}

std::optional<std::pair<Eigen::Isometry3d, long>> FootLocaliser::kinematicsAt(double t) const {
  if (history_.empty() || t < history_.front().time || t > history_.back().time) return std::nullopt;
  const auto after = std::lower_bound(history_.begin(), history_.end(), t, [](const Sample& h, double v) { return h.time < v; });
  if (after == history_.begin()) return std::pair{after->cam_T_foot, after->foot};
  const auto before = after - 1;
  if (before->foot != after->foot) return std::nullopt;  // a landing between them
  const double u = (t - before->time) / (after->time - before->time);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = (1 - u) * before->cam_T_foot.translation() + u * after->cam_T_foot.translation();
  out.linear() = Eigen::Quaterniond(before->cam_T_foot.linear()).slerp(u, Eigen::Quaterniond(after->cam_T_foot.linear())).toRotationMatrix();
  return std::pair{out, before->foot};
}

std::optional<FootLocaliser::Located> FootLocaliser::localise(double arrival, const Eigen::Isometry3d& map_T_object,
                                                             const Eigen::Isometry3d& cam_T_obj, double confidence) const {
  if (!(confidence >= options_.min_confidence)) return std::nullopt;
  const auto kinematics = kinematicsAt(arrival - options_.delay);
  if (!kinematics) return std::nullopt;
  return Located{map_T_object * cam_T_obj.inverse() * kinematics->first, kinematics->second};
}

}  // namespace sensable::robots
