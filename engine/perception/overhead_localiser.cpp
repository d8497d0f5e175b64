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

// The largest blob clear of the image border (a marker cut off by it has its
// centroid in the wrong place).
std::optional<Blob> largestWhole(std::vector<Blob> blobs, const MaskView& masks) {
  std::erase_if(blobs, [&](const Blob& b) { return b.left == 0 || b.top == 0 || b.left + b.width == masks.width || b.top + b.height == masks.height; });
  return largest(blobs);
}

}  // namespace

OverheadLocaliser::OverheadLocaliser(OverheadLocaliserConfig config)
    : config_(std::move(config)),
      // GroundPlane validates the camera and the pose.
      floor_(config_.camera, config_.world_to_camera),
      markers_(config_.camera, config_.world_to_camera * Eigen::Translation3d(0, 0, config_.marker_height)),
      camera_centre_(config_.world_to_camera.inverse().translation()),
      tracker_(config_.tracker) {
  const OverheadLocaliserConfig& c = config_;
  std::vector<int> classes = c.obstacles;
  classes.insert(classes.end(), {c.robot_front, c.robot_back, c.goal});
  for (const int k : classes)
    if (k < 0 || k >= kMaxColourClasses) throw InputError("overhead localiser", "class index", std::to_string(k) + " is not in [0, 8)");
  if (!(c.body_half_length > 0) || !(c.body_half_width > 0) || !(c.marker_height >= 0) || !(c.marker_separation >= 0) || c.min_area < 1)
    throw InputError("overhead localiser", "body, marker_height, marker_separation, min_area", "must be positive");
  if (!(c.body_height > 0) || !(c.body_height < camera_centre_.z()))
    throw InputError("overhead localiser", "body_height", "must be positive and below the camera");
}

maps::Polygon OverheadLocaliser::hiddenFloor(const maps::Pose2& robot) const {
  const maps::Polygon footprint = maps::transformed(maps::rectangle(config_.body_half_length, config_.body_half_width), robot);
  std::vector<Eigen::Vector2d> corners = footprint;
  // Each top corner's shadow: where the camera ray through it meets the floor.
  const double lift = camera_centre_.z() / (camera_centre_.z() - config_.body_height);
  for (const Eigen::Vector2d& p : footprint) corners.push_back(camera_centre_.head<2>() + lift * (p - camera_centre_.head<2>()));
  return maps::convexHull(std::move(corners));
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
  d.orientation = std::atan2(major_end.y() - centre.y(), major_end.x() - centre.x());
  // The pixel hull's corners, mapped one by one: the image hull of a convex floor
  // shape stays convex on the floor (a homography keeps lines), lens distortion aside.
  std::vector<Eigen::Vector2d> hull;
  for (const Eigen::Vector2d& corner : blob.hull) hull.push_back(world(corner));
  hull = maps::convexHull(std::move(hull));
  // An obstacle's reference point (maps::referencePoint): a bar's is the centre of its
  // extent along and across its axis, not its pixels' centroid. A bar a few pixels
  // wide loses an edge pixel along part of its length as it crosses the pixel grid,
  // which moves the centroid (and the hull's area centre) along it by centimetres -
  // 7 cm for a 1.4 m blade 6 pixels wide - but not its extent, which its end pixels
  // make. Anything stouter keeps its hull's area centroid: the extent moves with an
  // acute tip that the opening cuts (2 cm for a 40 degree tip at 1.6 cm pixels), and
  // with the axis of a blob that is barely elongated.
  d.position = on_markers ? centre : maps::referencePoint(hull, d.orientation);
  const maps::Pose2 frame{d.position.x(), d.position.y(), d.orientation};
  for (const Eigen::Vector2d& corner : hull) d.outline.push_back(frame.relative({corner.x(), corner.y(), 0}).position());
  // A hull that nearly fills its box along the axis (a bar, a rectangle) becomes the
  // box: four corners cost the planner's separating-axis tests a third of a pixel
  // hull's dozen, and the box still covers every pixel.
  const Eigen::AlignedBox2d box = maps::bounds(d.outline);
  if (std::abs(maps::signedArea(d.outline)) >= 0.85 * box.volume())
    d.outline = {box.corner(Eigen::AlignedBox2d::BottomLeft), box.corner(Eigen::AlignedBox2d::BottomRight),
                 box.corner(Eigen::AlignedBox2d::TopRight), box.corner(Eigen::AlignedBox2d::TopLeft)};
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
  const std::optional<Blob> front = largestWhole(blobsOf(c.robot_front), masks), back = largestWhole(blobsOf(c.robot_back), masks);
  if (front && back) {
    const Eigen::Vector2d f = toWorld(*front, true).position, b = toWorld(*back, true).position;
    if (c.marker_separation <= 0 || std::abs((f - b).norm() - c.marker_separation) <= 0.25 * c.marker_separation) {
      out.robot = maps::Pose2{(f.x() + b.x()) / 2, (f.y() + b.y()) / 2, std::atan2(f.y() - b.y(), f.x() - b.x())};
      body_ = hiddenFloor(*out.robot);
    }
  }
  if (const std::optional<Blob> goal = largest(blobsOf(c.goal))) out.goal = toWorld(*goal, false).position;
  for (const int k : c.obstacles)
    for (const Blob& blob : blobsOf(k)) out.obstacles.push_back(toWorld(blob, false));
  tracker_.update(time, out.obstacles, body_.empty() ? nullptr : &body_);
  return out;
}

}  // namespace sensable::perception
