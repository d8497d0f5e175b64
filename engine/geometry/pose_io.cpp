#include "engine/geometry/pose_io.h"
#include "engine/geometry/se3.h"

#include <cmath>
#include <fstream>
#include <vector>

#include "engine/core/error.h"
#include "engine/core/file_exists.h"

namespace sensable::geometry {

Eigen::Isometry3d loadPose(const std::string& path) {
  if (const char* problem = unreadableFileProblem(path)) throw InputError(path, "pose", problem);
  std::ifstream in(path);
  if (!in) throw InputError(path, "pose", "cannot be opened");
  std::vector<double> v;
  std::string token;
  while (in >> token) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(token, &used));
      if (used != token.size()) throw std::invalid_argument(token);
    } catch (const std::exception&) {
      throw InputError(path, "pose", "holds '" + token + "', not a number");
    }
    if (!std::isfinite(v.back())) throw InputError(path, "pose", "holds a value that is not finite");
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (v.size() == 6) {
    const Eigen::Vector3d theta_u(v[3], v[4], v[5]);
    if (theta_u.norm() > 0) pose.linear() = Eigen::AngleAxisd(theta_u.norm(), theta_u.normalized()).toRotationMatrix();
    pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    return pose;
  }
  if (v.size() != 16)
    throw InputError(path, "pose", "expected 16 numbers (4x4 cam_T_obj, row-major) or 6 (ViSP .pos), got " + std::to_string(v.size()));
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = v[std::size_t(4 * r + c)];
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) throw InputError(path, "pose", "the last row must be 0 0 0 1");
  pose.matrix() = m;
  validatePose(pose, path, 1e-4);  // files hold rounded digits
  return pose;
}

}  // namespace sensable::geometry
