#pragma once
// What a camera would see of a target, for many candidate viewpoints at once (thesis
// §7.3, §7.6, §8.5): the fraction of the target inside the image, and the fraction of
// what is inside that the rest of the scene leaves unoccluded. Planners use this
// header without Vulkan; the GPU engine and the CPU reference (reference.h) answer the
// same queries with the same definitions.
//
// Definitions, over the image plane at the query's resolution (areas in its pixels):
// - A: the area of the image where the target alone would be seen (its frontmost
//   surface, self-occlusion included, between the near and far planes);
// - B: the part of A where it stays frontmost with the rest of the scene and the
//   candidate's extra instances (the robot's own links) drawn too. A surface hides the
//   target only where it lies nearer by more than kContactTolerance of the depth, so
//   that a surface the target rests on or a decal lies on decides nothing by rounding:
//   it leaves the target seen;
// - A_ext: as A, over the image grown by `guard_band` of its size on every side.
// unoccluded = B / A and in_image = A / A_ext; both are 0 when A is. A target beyond
// the guard band, or behind the camera, counts as outside. Each method estimates these
// areas by sampling: the reference on a grid finer than the pixels, the GPU engine on
// a grid of a fixed number of samples over the target's projection.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

#include "engine/geometry/camera.h"

namespace sensable::visibility {

// Relative depth within which another surface counts as touching the target, not in
// front of it (visibility_rays.comp has the same figure).
inline constexpr double kContactTolerance = 1e-4;

// An extra model placed for one candidate only: a model added to the engine with
// addExtraModel (the robot's links at that configuration).
struct ExtraInstance {
  int model = 0;
  Eigen::Isometry3d world_T_model = Eigen::Isometry3d::Identity();
};

struct Viewpoint {
  Eigen::Isometry3d cam_T_world = Eigen::Isometry3d::Identity();  // OpenCV optical frame: x right, y down, z ahead
  std::vector<ExtraInstance> extra;
};

struct VisibilityQuery {
  // The real camera; its pinhole part is scaled to width x height (lens distortion is
  // not modelled).
  geometry::CameraModel camera;
  int width = 160, height = 120;
  int target = 0;  // index into the scene's objects
  double near_plane = 0.05, far_plane = 50;
  double guard_band = 0.5;
  // Throws InputError naming the field: no viewpoints, a target not in the scene
  // (`object_count`), intrinsics that see nothing, a bad resolution or range.
  void validate(std::size_t viewpoints, std::size_t object_count) const;
  // The camera's intrinsics at width x height.
  geometry::CameraModel scaledCamera() const;
};

struct ViewVisibility {
  double unoccluded = 0;  // B / A
  double in_image = 0;    // A / A_ext
  double target_pixels = 0;  // A, in pixels of the query's resolution
  bool visible() const { return target_pixels > 0 && unoccluded > 0; }
};

}  // namespace sensable::visibility
