#include "engine/visibility/visibility.h"

#include <cmath>
#include <string>

#include "engine/core/error.h"

namespace sensable::visibility {
namespace {

constexpr const char* kSource = "visibility query";

bool positive(double value) { return std::isfinite(value) && value > 0; }

}  // namespace

void VisibilityQuery::validate(std::size_t viewpoints, std::size_t object_count) const {
  if (viewpoints == 0) throw InputError(kSource, "viewpoints", "the batch is empty: give at least one viewpoint");
  if (target < 0 || std::size_t(target) >= object_count)
    throw InputError(kSource, "target", std::to_string(target) + " is not an object of the scene (it has " +
                                            std::to_string(object_count) + ")");
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192)
    throw InputError(kSource, "resolution", std::to_string(width) + "x" + std::to_string(height) + ": expected 1 to 8192 pixels each way");
  if (camera.width <= 0 || camera.height <= 0)
    throw InputError(kSource, "camera.size", "the camera's image size must be positive");
  if (!positive(camera.fx) || !positive(camera.fy) || !std::isfinite(camera.cx) || !std::isfinite(camera.cy))
    throw InputError(kSource, "camera.intrinsics", "fx and fy must be positive and cx, cy finite: these intrinsics see nothing");
  if (!positive(near_plane) || !std::isfinite(far_plane) || !(far_plane > near_plane))
    throw InputError(kSource, "near_plane/far_plane", "expected 0 < near < far, both finite");
  if (!std::isfinite(guard_band) || guard_band < 0 || guard_band > 4)
    throw InputError(kSource, "guard_band", "expected a fraction of the image size from 0 to 4");
}

geometry::CameraModel VisibilityQuery::scaledCamera() const {
  geometry::CameraModel scaled;
  const double sx = double(width) / camera.width, sy = double(height) / camera.height;
  scaled.width = width;
  scaled.height = height;
  scaled.fx = camera.fx * sx;
  scaled.fy = camera.fy * sy;
  // Pixel centres sit at +0.5: scale the pixel edges, not the centres.
  scaled.cx = (camera.cx + 0.5) * sx - 0.5;
  scaled.cy = (camera.cy + 0.5) * sy - 0.5;
  return scaled;
}

}  // namespace sensable::visibility
