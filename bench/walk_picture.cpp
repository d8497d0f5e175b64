#include "bench/walk_picture.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace sensable::bench {

void writeWalkPicture(const std::string& path, const WalkScenario& s, const maps::GridMap& terrain, const WalkRun& run) {
  const maps::GridGeometry& g = terrain.geometry();
  const double scale = std::clamp(1000.0 / std::max(g.rows, g.cols), 0.5, 4.0);  // pixels per cell
  const int width = int(g.cols * scale), height = int(g.rows * scale);
  cv::Mat image(height, width, CV_8UC3);
  const auto& h = terrain.layer(maps::kHeight);
  const float top = std::max(0.05f, h.maxCoeff());
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int row = std::min(g.rows - 1, int((height - 1 - y) / scale)), col = std::min(g.cols - 1, int(x / scale));
      const int shade = 235 - int(150 * std::clamp(h(row, col) / top, 0.0f, 1.0f));
      image.at<cv::Vec3b>(y, x) = {uchar(shade), uchar(shade), uchar(shade)};
    }
  auto pixel = [&](const Eigen::Vector2d& p) {
    return cv::Point(int((p.x() - g.origin.x()) / g.resolution * scale), int(height - 1 - (p.y() - g.origin.y()) / g.resolution * scale));
  };
  auto outline = [&](const maps::Polygon& polygon, const cv::Scalar& colour, int thickness) {
    std::vector<cv::Point> pts;
    for (const auto& v : polygon) pts.push_back(pixel(v));
    if (thickness < 0)
      cv::fillPoly(image, std::vector<std::vector<cv::Point>>{pts}, colour, cv::LINE_AA);
    else
      cv::polylines(image, std::vector<std::vector<cv::Point>>{pts}, true, colour, thickness, cv::LINE_AA);
  };
  // Obstacles where they ended (BGR: keep-out red, terrain brown).
  for (const maps::Obstacle& o : run.obstacles) {
    const maps::Pose2 pose = o.poseAt(run.end_time);
    for (const auto& piece : o.pieces)
      outline(maps::transformed(piece.outline, pose), o.kind == maps::ObstacleKind::Keepout ? cv::Scalar(60, 60, 220) : cv::Scalar(60, 110, 150), -1);
  }
  const maps::Polygon sole = s.robot.sole();
  for (const planners::PlannedStep& p : run.last_plan) outline(maps::transformed(sole, p.foothold.pose), {120, 120, 120}, 1);
  for (const WalkStep& step : run.steps) {
    if (step.waited) continue;
    const cv::Scalar colour = !step.collision.empty() ? cv::Scalar(0, 0, 255)
                              : step.foothold.foot == robots::Foot::Left ? cv::Scalar(200, 90, 20)
                                                                         : cv::Scalar(40, 160, 40);
    outline(maps::transformed(sole, step.foothold.pose), colour, 2);
  }
  cv::drawMarker(image, pixel(run.start.position()), {0, 0, 0}, cv::MARKER_CROSS, 16, 2);
  for (const Eigen::Vector2d& goal : s.goals)
    cv::circle(image, pixel(goal), std::max(3, int(s.goal_tolerance / g.resolution * scale)), {200, 0, 200}, 2, cv::LINE_AA);
  std::vector<uchar> png;
  if (!cv::imencode(".png", image, png) || !writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size())))
    throw InputError(path, "walk picture", "could not be written");
}

}  // namespace sensable::bench
