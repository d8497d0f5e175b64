#include "engine/visibility/view_measures.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"
#include "engine/geometry/camera.h"

namespace sensable::visibility {

HeadAngles headAnglesTo(const Eigen::Isometry3d& world_T_head, const Eigen::Vector3d& target_world) {
  const Eigen::Vector3d r = world_T_head.inverse() * target_world;  // eq. 8.4
  const double ground = std::hypot(r.x(), r.y());
  if (ground == 0 && r.z() == 0) return {};
  // atan2 rather than the thesis's atan(r_y / r_x): a target behind the head asks for
  // a yaw beyond 90 degrees, not the mirrored one in front.
  return {std::atan2(r.y(), r.x()), std::atan2(r.z(), ground)};  // eqs. 8.5, 8.6
}

FieldOfView fieldOfViewFromSensor(double sensor_width, double sensor_height, double focal_length) {
  return {2 * std::atan(sensor_width / (2 * focal_length)), 2 * std::atan(sensor_height / (2 * focal_length))};
}

FieldOfView fieldOfView(const geometry::CameraModel& camera) {
  const bool usable = camera.width > 0 && camera.height > 0 && std::isfinite(camera.fx) && std::isfinite(camera.fy) &&
                      camera.fx > 0 && camera.fy > 0 && std::isfinite(camera.cx) && std::isfinite(camera.cy);
  if (!usable) throw InputError("camera", "intrinsics", "a field of view needs a positive image size and focal lengths");
  return {std::atan(camera.cx / camera.fx) + std::atan((camera.width - camera.cx) / camera.fx),
          std::atan(camera.cy / camera.fy) + std::atan((camera.height - camera.cy) / camera.fy)};
}

double HeadLimits::pitchLimit(double yaw) const {
  if (!coupled_pitch) return pitch_max;
  const double set_yaw = std::min(std::abs(yaw), yaw_max);
  return std::max(0.0, std::min(pitch_max, coupled_intercept - coupled_slope * set_yaw));
}

double jointVisibilityCost(double angle, double limit, double fov, double out_of_view_cost) {
  const double beyond = std::abs(angle) - limit;
  if (!std::isfinite(beyond) || beyond > fov / 2) return out_of_view_cost;
  if (beyond <= 0) return 0;
  const double k = 2 * std::log(out_of_view_cost + 1) / fov;  // h(limit + fov / 2) = c
  return std::min(out_of_view_cost, std::exp(k * beyond) - 1);
}

double visibilityCost(const HeadAngles& angles, const VisibilityCostOptions& options) {
  const double c = options.out_of_view_cost;
  if (!std::isfinite(angles.yaw) || !std::isfinite(angles.pitch)) return c;
  const HeadLimits& limits = options.limits;
  return std::max(jointVisibilityCost(angles.yaw, limits.yaw_max, options.fov.horizontal, c),
                  jointVisibilityCost(angles.pitch, limits.pitchLimit(angles.yaw), options.fov.vertical, c));
}

double perceptiveCapability(double unoccluded_fraction, double distance, const PerceptiveCapabilityOptions& options) {
  if (!(options.w_unoccluded >= 0) || !(options.w_distance >= 0))
    throw InputError("perceptive capability", "weights", "w_unoccluded and w_distance must be zero or more");
  if (!(options.distance_scale > 0) || !std::isfinite(options.distance_scale))
    throw InputError("perceptive capability", "distance_scale", "must be a positive number of metres");
  if (!std::isfinite(unoccluded_fraction) || !std::isfinite(distance) || !std::isfinite(options.optimal_distance)) return 0;
  const double p_u = std::clamp(unoccluded_fraction, 0.0, 1.0);
  const double off = (distance - options.optimal_distance) / options.distance_scale;
  return options.w_unoccluded * p_u + options.w_distance * std::exp(-0.5 * off * off);
}

}  // namespace sensable::visibility
