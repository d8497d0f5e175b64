#pragma once
// Pose from 2D-3D correspondences for automatic initialisation (thesis §6.8 step G):
// DeMenthon and Davis's POSIT (1995), with the correction for unequal focal lengths
// (each image axis normalised by its own focal length), then a Levenberg-Marquardt
// refinement of the reprojection error; and the SE(3) average of several poses (eq.
// 6.25) that smooths initialisations over frames.
#include <Eigen/Geometry>

#include <span>
#include <string>

#include "engine/geometry/camera.h"

namespace sensable::init {

struct PoseEstimate {
  bool ok = false;
  Eigen::Isometry3d cam_T_obj = Eigen::Isometry3d::Identity();
  std::string why;  // when not ok: what made the correspondences unusable
  int iterations = 0;
  double rms_px = 0;  // reprojection error of the result
};

struct PositOptions {
  int max_iterations = 100;
  double tolerance = 1e-8;   // stop when no point's perspective correction changes by more
  bool refine = true;        // Levenberg-Marquardt on the reprojection error afterwards
  double min_spread = 1e-3;  // smallest singular value of the centred points over the largest: below, coplanar
};

// `object` points (model frame) and their undistorted `pixels` through the pinhole
// part of `camera`. Refuses, with a reason, fewer than four points, points that are
// coplanar or collinear, a solution behind the camera, and non-finite input.
PoseEstimate posit(std::span<const Eigen::Vector3d> object, std::span<const Eigen::Vector2d> pixels,
                   const geometry::CameraModel& camera, const PositOptions& options = {});

// The pose whose log-distance to all of `poses` is least (eq. 6.25): the iteration
// M <- M exp(mean_i log(M^-1 P_i)), from the first pose. Empty input is an error.
Eigen::Isometry3d averagePoses(std::span<const Eigen::Isometry3d> poses, int max_iterations = 20);

}  // namespace sensable::init
