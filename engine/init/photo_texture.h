#pragma once
// The thesis's photo-matching step (§6.8): a textured model from an untextured one
// and a photo taken at a known pose. Every triangle the photo sees (inside the image,
// facing the camera, not hidden by the model itself) takes its texture from the
// photo: the triangle is subdivided so that texture coordinates taken from the
// projection stay close to the true perspective mapping. Triangles the photo does
// not see stay untextured (a plain grey), so they give rendered views no features.
#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

#include "engine/geometry/camera.h"
#include "engine/render/model.h"

namespace sensable::gpu {
class Context;
}

namespace sensable::init {

struct PhotoTextureOptions {
  int subdivisions = 8;        // per triangle edge
  double depth_tolerance = 0.01;  // fraction of the depth within which a point counts as seen
};

struct PhotoTextured {
  render::Model model;
  int seen_triangles = 0, unseen_triangles = 0;
};

// `photo`: camera-size 8-bit gray (1 channel) or RGB (3). InputError for a photo of
// the wrong size, a pose that sees none of the model, or an empty model.
PhotoTextured photoTexture(gpu::Context& context, const render::Model& model, const geometry::CameraModel& camera,
                           const std::vector<std::uint8_t>& photo, int channels, const Eigen::Isometry3d& cam_T_obj,
                           const PhotoTextureOptions& options = {});

}  // namespace sensable::init
