#include "tools/visibility_map_command.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/gpu/context.h"
#include "engine/render/scene.h"
#include "engine/visibility/predicted_covariance.h"
#include "engine/visibility/visibility_engine.h"
#include "engine/visibility/visibility_map.h"
#include "tools/cli_errors.h"
#include "tools/cli_options.h"
#include "tools/grid_export.h"

namespace sensable::tools {
namespace {

struct Panel {
  std::string layer, title;
  double low = 0, high = 1;
  bool log_scale = false;
  std::string unit;
  double print_scale = 1;  // the legend's unit per layer unit
};

std::string number(double v, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

// One layer as a heat map, +y up, with its title and scale; grey where the layer has
// no value, white where it is infinite (nothing constrains the pose there).
cv::Mat drawPanel(const maps::GridMap& map, const Panel& p, const Eigen::Vector2d& target, int scale) {
  const maps::GridGeometry& g = map.geometry();
  const maps::GridMap::Layer& layer = map.layer(p.layer);
  cv::Mat value(g.rows, g.cols, CV_8UC1), colours;
  for (int row = 0; row < g.rows; ++row)
    for (int col = 0; col < g.cols; ++col) {
      double v = layer(row, col);
      if (p.log_scale) v = std::log10(std::max(v, 1e-12));
      const double low = p.log_scale ? std::log10(p.low) : p.low, high = p.log_scale ? std::log10(p.high) : p.high;
      value.at<std::uint8_t>(g.rows - 1 - row, col) = std::uint8_t(std::clamp((v - low) / std::max(high - low, 1e-12), 0.0, 1.0) * 255);
    }
  cv::applyColorMap(value, colours, cv::COLORMAP_VIRIDIS);
  for (int row = 0; row < g.rows; ++row)
    for (int col = 0; col < g.cols; ++col) {
      const float v = layer(row, col);
      if (std::isnan(v)) colours.at<cv::Vec3b>(g.rows - 1 - row, col) = {110, 110, 110};
      else if (std::isinf(v)) colours.at<cv::Vec3b>(g.rows - 1 - row, col) = {255, 255, 255};
    }
  cv::Mat big;
  cv::resize(colours, big, cv::Size(g.cols * scale, g.rows * scale), 0, 0, cv::INTER_NEAREST);
  const Eigen::Vector2d t = (target - g.origin) / g.resolution * scale;
  cv::drawMarker(big, cv::Point(int(t.x()), int(g.rows * scale - t.y())), {40, 40, 240}, cv::MARKER_TILTED_CROSS, 14, 2);
  cv::Mat panel(big.rows + 56, std::max(big.cols, 260), CV_8UC3, cv::Scalar(255, 255, 255));
  big.copyTo(panel(cv::Rect(0, 28, big.cols, big.rows)));
  cv::putText(panel, p.title, {4, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
  const std::string range = number(p.low * p.print_scale, 2) + " (dark) to " + number(p.high * p.print_scale, 2) + " " + p.unit +
                            (p.log_scale ? ", log scale" : "");
  cv::putText(panel, range, {4, big.rows + 48}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  return panel;
}

void writePicture(const maps::GridMap& map, const std::vector<double>& yaws, const Eigen::Vector2d& target, double out_of_view_cost,
                  const std::string& path) {
  std::vector<Panel> panels;
  for (const double yaw : yaws)
    panels.push_back({visibility::visibilityCostLayer(yaw), "visibility cost, torso yaw " + number(yaw, 0) + " deg", 0, out_of_view_cost, false, "", 1});
  panels.push_back({visibility::kOcclusionCostLayer, "occlusion cost (hidden fraction)", 0, 1, false, "", 1});
  // Translation deviation on a log scale between its finite extremes; white where infinite.
  double low = INFINITY, high = 0;
  const maps::GridMap::Layer& sd = map.layer(visibility::kTranslationSdLayer);
  for (Eigen::Index i = 0; i < sd.size(); ++i)
    if (std::isfinite(sd.data()[i])) low = std::min(low, double(sd.data()[i])), high = std::max(high, double(sd.data()[i]));
  if (!(high > 0)) low = high = 1e-3;
  panels.push_back({visibility::kTranslationSdLayer, "predicted translation sd (1 px edges)", low, std::max(high, low * 1.01), true, "mm", 1000});
  std::vector<cv::Mat> drawn;
  const int scale = std::max(1, 300 / std::max(map.geometry().rows, map.geometry().cols));
  for (const Panel& p : panels) drawn.push_back(drawPanel(map, p, target, scale));
  const int columns = 3, width = drawn[0].cols, height = drawn[0].rows;
  const int rows = int((drawn.size() + columns - 1) / columns);
  cv::Mat sheet(rows * height, columns * width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < drawn.size(); ++i)
    drawn[i].copyTo(sheet(cv::Rect(int(i % columns) * width, int(i / columns) * height, width, height)));
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", sheet, png) || !writeFileAtomically(path, {reinterpret_cast<const char*>(png.data()), png.size()}))
    throw InputError(path, "picture", "cannot be written");
}

std::string withExtension(const std::string& path, const std::string& extension) {
  const std::size_t dot = path.find_last_of('.'), slash = path.find_last_of('/');
  const bool has = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (has ? path.substr(0, dot) : path) + extension;
}

}  // namespace

void addVisibilityMapOptions(CLI::App& app, VisibilityMapCommandOptions& o) {
  app.add_option("scene", o.scene, "the scene (JSON, see engine/render/scene.h)")->required()->check(existingFile());
  app.add_option("--target", o.target, "the object to see")->required();
  app.add_option("-o,--out", o.out, "the picture (PNG)")->required();
  app.add_option("--grids", o.grids, "the grids, .npy (with a .txt of layer names) or .csv (default: the picture's name, .npy)");
  app.add_option("--camera-height", o.camera_height, "the head camera's height above the floor, metres")->capture_default_str()->check(positive());
  app.add_option("--cell", o.cell, "floor cell size, metres")->capture_default_str()->check(inRange(0.005, 10));
  app.add_option("--area", o.area, "floor area x0,y0,x1,y1 in metres (default: 3 m around the target)")->delimiter(',')->expected(4);
  app.add_option("--yaws", o.yaws, "torso yaws, degrees, for the visibility cost")->delimiter(',')->capture_default_str();
  app.add_option("--camera", o.camera, "the head camera's calibration (default: 640x480, 53 degrees wide, the Flea2 behind 4.8 mm)")
      ->check(existingFile());
  addDeviceOption(app, o.device);
}

int runVisibilityMap(const VisibilityMapCommandOptions& o) {
  if (withExtension(o.out, ".png") != o.out) throw InputError(o.out, "--out", "expected a .png file name");
  const std::string grids = o.grids.empty() ? withExtension(o.out, ".npy") : o.grids;
  if (withExtension(grids, ".npy") != grids && withExtension(grids, ".csv") != grids)
    throw InputError(grids, "--grids", "expected a .npy or .csv file name");
  const render::Scene scene = render::loadScene(o.scene);
  visibility::VisibilityMapOptions options;
  options.target = scene.findObject(o.target);
  if (options.target < 0) throw InputError(o.scene, "--target", "no object named '" + o.target + "' in the scene");
  options.camera_height = o.camera_height;
  options.cell = o.cell;
  options.torso_yaws_deg = o.yaws;
  if (!o.area.empty()) {
    if (!(o.area[2] > o.area[0] && o.area[3] > o.area[1])) throw InputError("--area", "x0,y0,x1,y1", "needs x1 > x0 and y1 > y0");
    options.area = Eigen::AlignedBox2d(Eigen::Vector2d(o.area[0], o.area[1]), Eigen::Vector2d(o.area[2], o.area[3]));
  }
  if (!o.camera.empty()) options.camera = geometry::loadCamera(o.camera);
  for (const double yaw : o.yaws)
    if (!std::isfinite(yaw)) throw InputError("--yaws", "yaw", "must be finite");
  gpu::ContextOptions context_options;
  context_options.device = o.device;
  gpu::Context context(context_options);
  visibility::VisibilityEngine engine(context, scene);
  visibility::CovariancePredictor predictor(scene);
  const maps::GridMap map = visibility::visibilityMap(scene, engine, predictor, options);
  const Eigen::Vector3d centre = visibility::objectCentre(scene, options.target);
  writeGridLayers(map, grids);
  writePicture(map, o.yaws, centre.head<2>(), options.cost.out_of_view_cost, o.out);
  std::printf("wrote %s (%d x %d cells of %.3f m) and %s\n", o.out.c_str(), map.geometry().cols, map.geometry().rows, o.cell, grids.c_str());
  return 0;
}

}  // namespace sensable::tools
