#pragma once
// Projection through a CameraModel exactly as cv::projectPoints computes it: camera
// frame x right, y down, z forward; pixel (0, 0) is the centre of the top-left pixel;
// radial k1-k6 (rational model) and tangential p1, p2 distortion.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/geometry/camera.h"

namespace sensable::geometry {

// Normalised coordinates (x/z, y/z) after lens distortion.
Eigen::Vector2d distortNormalized(const CameraModel& camera, const Eigen::Vector2d& normalized);

// Pixel of a camera-frame point; the point must lie in front of the camera (z > 0).
Eigen::Vector2d projectToPixel(const CameraModel& camera, const Eigen::Vector3d& point_in_camera);

// Pixel of an object-frame point seen from pose cam_T_obj.
Eigen::Vector2d project(const CameraModel& camera, const Eigen::Isometry3d& cam_T_obj, const Eigen::Vector3d& point);

// The pinhole (undistorted) pixel whose distorted image is `pixel`: the inverse of the
// lens model, as cv::undistortPoints with P = K computes it.
Eigen::Vector2d undistortPixel(const CameraModel& camera, const Eigen::Vector2d& pixel);

// Camera-frame point at depth z (along the optical axis) behind an undistorted
// pixel: the inverse of the pinhole part of the projection, used on rendered depth.
Eigen::Vector3d unprojectPinhole(const CameraModel& camera, const Eigen::Vector2d& pixel, double z);

}  // namespace sensable::geometry
