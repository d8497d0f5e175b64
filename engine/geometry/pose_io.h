#pragma once
// Pose files: a 4x4 row-major matrix (16 numbers, whitespace separated) or a ViSP
// .pos vector (tx ty tz, then the rotation as theta*u); both cam_T_obj, metres.
#include <Eigen/Geometry>

#include <string>

namespace sensable::geometry {

// Throws InputError naming the file for a missing file, a wrong count, a non-finite
// value or a matrix that is not a rigid motion.
Eigen::Isometry3d loadPose(const std::string& path);

}  // namespace sensable::geometry
