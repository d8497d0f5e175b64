#pragma once
// The thesis's measures of how well a camera can see a target, as plain functions for
// the planners (no GPU): the head angles that centre a target (eqs. 8.4-8.6), the
// visibility cost that rises as the target leaves the range the head can centre it in
// (eqs. 8.7-8.8), the field of view of a camera, and the perceptive capability of a
// reaching configuration (eq. 7.3). Angles are radians; distances metres.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sensable::geometry {
struct CameraModel;
}

namespace sensable::visibility {

struct HeadAngles {
  double yaw = 0;    // about the head frame's z, positive to the left
  double pitch = 0;  // positive upwards
};

// Eqs. 8.4-8.6: the head yaw and pitch that put `target_world` at the image centre,
// seen from `world_T_head`, a head frame with x forward, y left and z up (for a
// walking robot, the torso's position 1.4 m up with its yaw). A target at the head's
// own position has no direction: yaw and pitch are then 0.
HeadAngles headAnglesTo(const Eigen::Isometry3d& world_T_head, const Eigen::Vector3d& target_world);

struct FieldOfView {
  double horizontal = 0;
  double vertical = 0;
};

// fov = 2 atan(d / 2f) for a sensor of size d behind a lens of focal length f (any one
// unit). The Flea2 on HRP-2, 4.8 x 3.6 mm behind 4.8 mm: 53.13 x 41.11 degrees.
FieldOfView fieldOfViewFromSensor(double sensor_width, double sensor_height, double focal_length);
// From calibrated intrinsics: the angle between the rays through the image's left
// and right (top and bottom) borders, so an off-centre principal point is allowed for.
// Throws InputError for a camera without a positive size and focal lengths.
FieldOfView fieldOfView(const geometry::CameraModel& camera);

// HRP-2's head (thesis Fig. 8.2). With `coupled_pitch`, the robot's self-collision
// rule also bounds the pitch: at most coupled_intercept - coupled_slope * |yaw|, yaw
// being the one the head is set to (clamped to its limit). With the defaults that rule
// binds only beyond |yaw| = 28.6 degrees, which is why the thesis's costmaps with it
// "differ slightly".
struct HeadLimits {
  double yaw_max = 45.0 * EIGEN_PI / 180.0;
  double pitch_max = 28.0 * EIGEN_PI / 180.0;
  bool coupled_pitch = false;
  double coupled_intercept = 45.0 * EIGEN_PI / 180.0;
  double coupled_slope = 0.5952;
  // The pitch limit when the target asks for `yaw`.
  double pitchLimit(double yaw) const;
};

struct VisibilityCostOptions {
  HeadLimits limits;
  FieldOfView fov = fieldOfViewFromSensor(4.8, 3.6, 4.8);
  double out_of_view_cost = 10;  // c of eq. 8.8
};

// Eq. 8.8 for one joint: 0 while |angle| <= limit, then exp(k (|angle| - limit)) - 1 up
// to `out_of_view_cost` at limit + fov / 2, where k = 2 ln(c + 1) / fov, and c beyond.
double jointVisibilityCost(double angle, double limit, double fov, double out_of_view_cost);
// Eq. 8.7: the larger of the yaw and pitch costs, yaw against the horizontal field of
// view and pitch against the vertical one. A non-finite angle costs c.
double visibilityCost(const HeadAngles& angles, const VisibilityCostOptions& options = {});

// Eq. 7.3 weights. The thesis writes exp(-(d - d_opt)^2 / 2) with d in metres;
// distance_scale divides d - d_opt first (1: the thesis's form).
struct PerceptiveCapabilityOptions {
  double w_unoccluded = 0.5;
  double w_distance = 0.5;
  double optimal_distance = 0.5;
  double distance_scale = 1.0;
};

// Eq. 7.3: w_u p_u + w_dist exp(-((d - d_opt) / scale)^2 / 2), for the unoccluded
// fraction p_u in [0, 1] and the camera-to-target distance d. A non-finite input
// gives 0 (nothing can be said of the view). Throws InputError for negative weights
// or a scale that is not positive.
double perceptiveCapability(double unoccluded_fraction, double distance, const PerceptiveCapabilityOptions& options = {});

}  // namespace sensable::visibility
