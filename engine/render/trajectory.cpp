#include "engine/render/trajectory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <fstream>
#include <random>
#include <sstream>

#include "engine/core/error.h"

namespace sensable::render {
namespace {

// A smooth random signal in [-1, 1]: a few sinusoids with random frequencies and phases.
class Wander {
 public:
  Wander(std::mt19937& rng, double max_hz) {
    std::uniform_real_distribution<double> hz(0.1 * max_hz, max_hz), phase(0, 2 * M_PI);
    for (auto& t : terms_) t = {hz(rng), phase(rng)};
  }
  double operator()(double t) const {
    double v = 0;
    for (const auto& [f, p] : terms_) v += std::sin(2 * M_PI * f * t + p);
    return v / double(terms_.size());
  }

 private:
  std::array<std::pair<double, double>, 4> terms_;
};

Eigen::Isometry3d withShake(const Eigen::Isometry3d& pose, double roll, double pitch, double yaw) {
  Eigen::Isometry3d p = pose;
  p.linear() = pose.linear() * (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
                                   .toRotationMatrix();
  return p;
}

std::vector<CameraSample> keyframes(const std::string& path, double fps) {
  std::ifstream in(path);
  if (!in) throw ParseError(path, 0, "cannot be opened");
  std::vector<std::pair<double, Eigen::Isometry3d>> keys;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream s(line);
    double v[8];
    int n = 0;
    while (n < 8 && s >> v[n]) ++n;
    std::string rest;
    if (n == 0 && !(s.clear(), s >> rest)) continue;  // blank or comment
    if (n != 8 || (s >> rest)) throw ParseError(path, number, "expected 't x y z qw qx qy qz'");
    const Eigen::Quaterniond q(v[4], v[5], v[6], v[7]);
    if (!(q.norm() > 1e-9) || !std::isfinite(q.norm())) throw ParseError(path, number, "the quaternion is zero or not finite");
    if (!keys.empty() && !(v[0] > keys.back().first)) throw ParseError(path, number, "times must increase");
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = q.normalized().toRotationMatrix();
    pose.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    keys.emplace_back(v[0], pose);
  }
  if (keys.size() < 2) throw ParseError(path, 0, "needs at least two keyframes");
  std::vector<CameraSample> out;
  std::size_t k = 0;
  for (double t = keys.front().first; t <= keys.back().first + 1e-9; t += 1.0 / fps) {
    while (k + 2 < keys.size() && t > keys[k + 1].first) ++k;
    const double a = std::clamp((t - keys[k].first) / (keys[k + 1].first - keys[k].first), 0.0, 1.0);
    const Eigen::Quaterniond q0(keys[k].second.linear()), q1(keys[k + 1].second.linear());
    CameraSample sample;
    sample.time = t;
    sample.world_T_cam.linear() = q0.slerp(a, q1).toRotationMatrix();
    sample.world_T_cam.translation() = (1 - a) * keys[k].second.translation() + a * keys[k + 1].second.translation();
    out.push_back(sample);
  }
  return out;
}

}  // namespace

Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitY().cross(z);  // looking straight up or down
  x.normalize();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = z.cross(x);
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

std::vector<CameraSample> makeTrajectory(const TrajectoryOptions& o) {
  if (!(o.fps > 0) || o.fps > 1000) throw InputError("trajectory", "fps", "must be in (0, 1000]");
  if (!(o.duration >= 0) || o.duration > 3600) throw InputError("trajectory", "duration", "must be in [0, 3600] seconds");
  if (o.type.rfind("keyframes:", 0) == 0) return keyframes(o.type.substr(10), o.fps);
  Eigen::Vector3d front(o.front.x(), o.front.y(), 0);
  if (front.norm() < 1e-9) throw InputError("trajectory", "front", "must have a horizontal component");
  front.normalize();
  const Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(front);  // to the camera's left when facing the target
  std::mt19937 rng(o.seed);
  std::function<Eigen::Isometry3d(double)> at;
  double duration = o.duration;
  if (o.type == "semicircle") {
    if (duration == 0) duration = 23;
    at = [&, duration](double t) {
      const double s = t / duration;  // 0 .. 1
      const double angle = M_PI * (s - 0.5);  // -90 .. +90 degrees around the target
      const double distance = 1.6 + 0.6 * std::sin(2 * M_PI * s), height = 1.0 + 0.5 * std::sin(M_PI * s);
      const Eigen::Vector3d eye = o.target + distance * (std::cos(angle) * front + std::sin(angle) * side) +
                                  Eigen::Vector3d(0, 0, height - o.target.z());
      return lookAt(eye, o.target);
    };
  } else if (o.type == "tripod") {
    if (duration == 0) duration = 10;
    const Eigen::Vector3d eye = o.target + 2.0 * front + Eigen::Vector3d(0, 0, 1.2 - o.target.z());
    at = [eye, &o](double) { return lookAt(eye, o.target); };
  } else if (o.type == "walking") {
    if (duration == 0) duration = 12;
    const double cycle = 0.7;  // seconds per step
    const Wander shake_roll(rng, 6.0), shake_pitch(rng, 6.0), shake_yaw(rng, 6.0);
    at = [&, duration, cycle, shake_roll, shake_pitch, shake_yaw](double t) {
      const double start = 4.0, stop = 1.0;  // metres in front of the target
      const double distance = start + (stop - start) * std::min(t / duration, 1.0);
      const double sway = 0.03 * std::sin(M_PI * t / cycle);        // one side per step
      const double bob = 0.015 * std::cos(2 * M_PI * t / cycle);    // twice per stride
      const Eigen::Vector3d eye = o.target + distance * front + sway * side + Eigen::Vector3d(0, 0, 1.45 + bob - o.target.z());
      const double deg = M_PI / 180;
      return withShake(lookAt(eye, o.target), 0.8 * deg * shake_roll(t), 1.0 * deg * shake_pitch(t), 1.0 * deg * shake_yaw(t));
    };
  } else if (o.type == "handheld") {
    if (duration == 0) duration = 10;
    const Wander wx(rng, 0.3), wy(rng, 0.3), wz(rng, 0.3), jr(rng, 2.0), jp(rng, 2.0), jy(rng, 2.0);
    at = [&, wx, wy, wz, jr, jp, jy](double t) {
      const Eigen::Vector3d eye = o.target + 1.5 * front + 0.4 * wx(t) * side + 0.3 * wy(t) * front +
                                  Eigen::Vector3d(0, 0, 1.1 + 0.2 * wz(t) - o.target.z());
      const double deg = M_PI / 180;
      return withShake(lookAt(eye, o.target), 2 * deg * jr(t), 2 * deg * jp(t), 2 * deg * jy(t));
    };
  } else {
    throw InputError("trajectory", "type",
                     "unknown trajectory '" + o.type + "' (semicircle, tripod, walking, handheld or keyframes:FILE)");
  }
  std::vector<CameraSample> out;
  const int frames = std::max(1, int(std::floor(duration * o.fps + 1e-9)));
  for (int i = 0; i < frames; ++i) {
    const double t = double(i) / o.fps;
    out.push_back({t, at(t)});
  }
  return out;
}

}  // namespace sensable::render
