#include "engine/eval/reference_poses.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/core/error.h"
#include "engine/core/file_exists.h"
#include "engine/core/file_pattern.h"
#include "engine/geometry/pose_io.h"

namespace sensable::eval {
namespace {

// The numbers of one line, or ParseError naming what is not a finite number.
std::vector<double> numbersOf(const std::string& line, const std::string& file, int line_number) {
  std::istringstream in(line);
  std::vector<double> v;
  std::string token;
  while (in >> token) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size()) throw ParseError(file, line_number, "'" + token + "' is not a number");
    if (!std::isfinite(x)) throw ParseError(file, line_number, "a value is not finite");
    v.push_back(x);
  }
  return v;
}

Eigen::Isometry3d fromTranslationQuaternion(const double* t, const double* q, const std::string& file, int line_number) {
  const Eigen::Quaterniond rotation(q[3], q[0], q[1], q[2]);  // given as qx qy qz qw
  if (std::abs(rotation.norm() - 1) > 1e-3) throw ParseError(file, line_number, "the quaternion is not of unit length");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation.normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return pose;
}

// Calls `each` with the numbers of every line that is neither blank nor a comment.
template <class Each>
void forEachLine(const std::string& path, Each&& each) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "reference poses", "cannot be opened");
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    each(numbersOf(line, path, n), n);
  }
}

}  // namespace

PoseFormat poseFormatNamed(const std::string& name, const std::string& source) {
  if (name == "matrices") return PoseFormat::Matrices;
  if (name == "tum") return PoseFormat::Tum;
  if (name == "poses") return PoseFormat::Poses;
  if (name == "sequence_csv") return PoseFormat::SequenceCsv;
  throw InputError(source, "format", "'" + name + "' is not one of matrices, tum, poses, sequence_csv");
}

std::vector<std::optional<Eigen::Isometry3d>> loadReferencePoses(const ReferenceSpec& spec, const std::vector<double>& frame_times) {
  const std::size_t frames = frame_times.size();
  std::vector<std::optional<Eigen::Isometry3d>> out(frames);
  switch (spec.format) {
    case PoseFormat::Matrices: {
      if (!isIndexPattern(spec.path))
        throw InputError(spec.path, "reference poses", "a matrices pattern needs exactly one integer conversion such as %04d");
      for (std::size_t f = 0; f < frames; ++f) {
        const std::string file = patternFile(spec.path, spec.first_index + int(f));
        if (fileExists(file)) out[f] = geometry::loadPose(file);
      }
      break;
    }
    case PoseFormat::Tum: {
      std::vector<std::pair<double, Eigen::Isometry3d>> timed;
      forEachLine(spec.path, [&](const std::vector<double>& v, int n) {
        if (v.size() != 8) throw ParseError(spec.path, n, "expected 8 numbers (timestamp tx ty tz qx qy qz qw), got " + std::to_string(v.size()));
        if (!timed.empty() && v[0] <= timed.back().first) throw ParseError(spec.path, n, "timestamps must increase");
        timed.emplace_back(v[0], fromTranslationQuaternion(&v[1], &v[4], spec.path, n));
      });
      for (std::size_t f = 0; f < frames; ++f) {
        const auto after = std::lower_bound(timed.begin(), timed.end(), frame_times[f],
                                            [](const auto& entry, double t) { return entry.first < t; });
        double best = spec.time_tolerance;
        for (auto it : {after, after == timed.begin() ? timed.end() : after - 1})
          if (it != timed.end() && std::abs(it->first - frame_times[f]) <= best) best = std::abs(it->first - frame_times[f]), out[f] = it->second;
      }
      break;
    }
    case PoseFormat::Poses: {
      forEachLine(spec.path, [&](const std::vector<double>& v, int n) {
        if (v.size() != 9 && v.size() != 10)
          throw ParseError(spec.path, n, "expected [object] frame tx ty tz qx qy qz qw confidence, got " + std::to_string(v.size()) + " numbers");
        const std::size_t skip = v.size() - 9;
        if (skip == 1 && int(v[0]) != spec.object) return;
        if (skip == 0 && spec.object != 0) return;
        const double frame = v[skip];
        if (frame < 0 || frame != std::floor(frame)) throw ParseError(spec.path, n, "the frame index must be a whole number >= 0");
        if (std::size_t(frame) < frames) out[std::size_t(frame)] = fromTranslationQuaternion(&v[skip + 1], &v[skip + 4], spec.path, n);
      });
      break;
    }
    case PoseFormat::SequenceCsv: {
      std::ifstream in(spec.path);
      if (!in) throw InputError(spec.path, "reference poses", "cannot be opened");
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) {
        if (n == 1 || line.find_first_not_of(" \t\r") == std::string::npos) continue;  // the header
        std::vector<std::string> cells;
        std::stringstream row(line);
        for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
        if (cells.size() != 10) throw ParseError(spec.path, n, "expected frame,time,object,tx,ty,tz,qx,qy,qz,qw");
        if (cells[2] != spec.object_name) continue;
        cells.erase(cells.begin() + 2);
        std::string numbers;
        for (const std::string& c : cells) numbers += c + " ";
        const std::vector<double> v = numbersOf(numbers, spec.path, n);
        if (v[0] < 0 || v[0] != std::floor(v[0])) throw ParseError(spec.path, n, "the frame index must be a whole number >= 0");
        if (std::size_t(v[0]) < frames) out[std::size_t(v[0])] = fromTranslationQuaternion(&v[2], &v[5], spec.path, n);
      }
      break;
    }
  }
  if (frames > 0 && std::none_of(out.begin(), out.end(), [](const auto& p) { return p.has_value(); }))
    throw InputError(spec.path, "reference poses", "cover none of the " + std::to_string(frames) + " frames");
  return out;
}

}  // namespace sensable::eval
