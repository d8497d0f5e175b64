#include "engine/perception/overhead_localiser.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"
#include "engine/geometry/projection.h"
#include "engine/perception/colour_classes.h"

namespace sensable::perception {
namespace {

// The largest blob of a class, if any.
std::optional<Blob> largest(const std::vector<Blob>& blobs) {
  if (blobs.empty()) return std::nullopt;
  return *std::max_element(blobs.begin(), blobs.end(), [](const Blob& a, const Blob& b) { return a.area < b.area; });
}

}  // namespace

OverheadLocaliser::OverheadLocaliser(OverheadLocaliserConfig config)
    : config_(std::move(config)),
      // GroundPlane validates the camera and the pose.
      floor_(config_.camera, config_.world_to_camera),
      markers_(config_.camera, config_.world_to_camera * Eigen::Translation3d(0, 0, config_.marker_height)),
      tracker_(config_.tracker) {
  const OverheadLocaliserConfig& c = config_;
  std::vector<int> classes = c.obstacles;
  classes.insert(classes.end(), {c.robot_front, c.robot_back, c.goal});
  for (const int k : classes)
    if (k < 0 || k >= kMaxColourClasses) throw InputError("overhead localiser", "class index", std::to_string(k) + " is not in [0, 8)");
  if (!(c.body_half_length > 0) || !(c.body_half_width > 0) || !(c.marker_height >= 0) || c.min_area < 1)
    throw InputError("overhead localiser", "body, marker_height, min_area", "must be positive");
}

maps::ObstacleDetection OverheadLocaliser::toWorld(const Blob& blob, bool on_markers) const {
  // The plane z = marker_height is the floor homography of a world lifted by it.
  const geometry::GroundPlane& plane = on_markers ? markers_ : floor_;
  const Eigen::Vector2d axis(std::cos(blob.orientation), std::sin(blob.orientation));
  auto world = [&](const Eigen::Vector2d& pixel) {
    Eigen::Vector2d floor;
    if (!plane.toFloor(geometry::undistortPixel(config_.camera, pixel), floor))
      throw InputError("overhead localiser", "blob", "lies above the horizon of its plane");
    return floor;
  };
  const Eigen::Vector2d centre = world(blob.centroid);
  const Eigen::Vector2d major_end = world(blob.centroid + blob.major * axis);
  const Eigen::Vector2d minor_end = world(blob.centroid + blob.minor * Eigen::Vector2d(-axis.y(), axis.x()));
  maps::ObstacleDetection d;
  d.position = centre;
  d.orientation = std::atan2(major_end.y() - centre.y(), major_end.x() - centre.x());
  // A uniform rectangle's equivalent ellipse has semi-axes of side / sqrt(3): its half
  // sides are sqrt(3) / 2 of them.
  d.half_length = (major_end - centre).norm() * std::sqrt(3.0) / 2;
  d.half_width = (minor_end - centre).norm() * std::sqrt(3.0) / 2;
  return d;
}

OverheadObservation OverheadLocaliser::update(double time, const MaskView& masks) {
  const OverheadLocaliserConfig& c = config_;
  auto blobsOf = [&](int k) { return findBlobs(masks, std::uint8_t(1u << k), c.min_area); };
  OverheadObservation out;
  const std::optional<Blob> front = largest(blobsOf(c.robot_front)), back = largest(blobsOf(c.robot_back));
  if (front && back) {
    const Eigen::Vector2d f = toWorld(*front, true).position, b = toWorld(*back, true).position;
    out.robot = maps::Pose2{(f.x() + b.x()) / 2, (f.y() + b.y()) / 2, std::atan2(f.y() - b.y(), f.x() - b.x())};
    body_ = maps::transformed(maps::rectangle(c.body_half_length, c.body_half_width), *out.robot);
  }
  if (const std::optional<Blob> goal = largest(blobsOf(c.goal))) out.goal = toWorld(*goal, false).position;
  for (const int k : c.obstacles)
    for (const Blob& blob : blobsOf(k)) {
      const maps::ObstacleDetection d = toWorld(blob, false);
      if (!body_.empty() && maps::contains(body_, d.position)) continue;  // the robot's own colours, or half-hidden
      out.obstacles.push_back(d);
    }
  tracker_.update(time, out.obstacles, body_.empty() ? nullptr : &body_);
  return out;
}

}  // namespace sensable::perception
