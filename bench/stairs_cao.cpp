#include "bench/stairs_cao.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <vector>

#include "engine/core/error.h"

namespace sensable::bench {
namespace {

using Polygon = std::vector<Eigen::Vector3d>;

Eigen::Vector3d newellNormal(const Polygon& p) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) n += p[i].cross(p[(i + 1) % p.size()]);
  return n;
}

// Orders `face` counter-clockwise seen from `outward` (ViSP's convention, as in
// cube.cao) and starts it at a convex corner, since ViSP takes a face's plane from
// its first three points.
Polygon orient(Polygon face, const Eigen::Vector3d& outward) {
  if (newellNormal(face).dot(outward) < 0) std::reverse(face.begin(), face.end());
  const std::size_t n = face.size();
  for (std::size_t s = 0; s < n; ++s) {
    const Eigen::Vector3d& a = face[s];
    const Eigen::Vector3d& b = face[(s + 1) % n];
    const Eigen::Vector3d& c = face[(s + 2) % n];
    if ((b - a).cross(c - b).dot(outward) > 1e-12) {
      std::rotate(face.begin(), face.begin() + long(s), face.end());
      break;
    }
  }
  return face;
}

}  // namespace

std::string stairsCao(int steps, double width, double rise, double run) {
  const double y = width / 2, depth = steps * run, top = steps * rise;
  std::vector<Polygon> faces;
  faces.push_back(orient({{depth, -y, 0}, {depth, y, 0}, {depth, y, top}, {depth, -y, top}}, Eigen::Vector3d::UnitX()));  // back
  faces.push_back(orient({{0, -y, 0}, {0, y, 0}, {depth, y, 0}, {depth, -y, 0}}, -Eigen::Vector3d::UnitZ()));              // bottom
  for (int i = 0; i < steps; ++i) {
    const double x0 = i * run, x1 = x0 + run, z0 = i * rise, z1 = z0 + rise;
    faces.push_back(orient({{x0, -y, z0}, {x0, y, z0}, {x0, y, z1}, {x0, -y, z1}}, -Eigen::Vector3d::UnitX()));  // riser
    faces.push_back(orient({{x0, -y, z1}, {x0, y, z1}, {x1, y, z1}, {x1, -y, z1}}, Eigen::Vector3d::UnitZ()));   // tread
  }
  for (const double side : {-y, y}) {  // the profile: along the floor, up the back, down the steps
    Polygon profile{{0, side, 0}, {depth, side, 0}, {depth, side, top}};
    for (int i = steps - 1; i >= 0; --i) {
      profile.push_back({i * run, side, (i + 1) * rise});
      if (i > 0) profile.push_back({i * run, side, i * rise});
    }
    faces.push_back(orient(profile, Eigen::Vector3d(0, side > 0 ? 1 : -1, 0)));
  }
  std::vector<Eigen::Vector3d> points;
  std::ostringstream face_lines;
  for (const Polygon& f : faces) {
    face_lines << f.size();
    for (const Eigen::Vector3d& p : f) {  // faces share their corners, so ViSP sees each edge once
      std::size_t index = 0;
      while (index < points.size() && (points[index] - p).norm() > 1e-12) ++index;
      if (index == points.size()) points.push_back(p);
      face_lines << ' ' << index;
    }
    face_lines << '\n';
  }
  std::ostringstream out;
  out << std::fixed << std::setprecision(6) << "V1\n# the stairs of scenes/*.json, written by sensable bench track\n"
      << points.size() << '\n';
  for (const Eigen::Vector3d& p : points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  out << "0\n0\n" << faces.size() << '\n' << face_lines.str() << "0\n0\n";  // no lines, line faces, cylinders or circles
  return out.str();
}

std::string writeStairsCao(const std::string& scene_path, const std::string& path_prefix) {
  std::ifstream in(scene_path);
  if (!in) throw InputError(scene_path, "scene", "cannot be opened");
  const nlohmann::json scene = nlohmann::json::parse(in);
  const nlohmann::json& shape = scene.at("objects").at(0).at("shape");
  if (shape.at("type") != "stairs") throw InputError(scene_path, "objects[0].shape", "is not the stairs");
  const std::string path = path_prefix + ".stairs.cao";
  std::ofstream(path) << stairsCao(shape.at("steps").get<int>(), shape.at("width").get<double>(), shape.at("rise").get<double>(),
                                   shape.at("run").get<double>());
  return path;
}

}  // namespace sensable::bench
