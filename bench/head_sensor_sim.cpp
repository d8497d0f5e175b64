#include "bench/head_sensor_sim.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "bench/sim_world.h"
#include "engine/core/error.h"
#include "engine/maps/range_height_gpu.h"
#include "engine/perception/floor_mosaic.h"
#include "engine/render/renderer.h"
#include "engine/render/scene.h"

namespace sensable::bench {
namespace {

enum : std::uint32_t { kFloorId = 1, kSceneId = 10, kObstacleId = 100 };

// The head: a pinhole camera at the robot's camera height over the feet's midpoint,
// looking along the body's heading, pitched down.
struct HeadRig {
  geometry::CameraModel camera;
  double height = 1, pitch = 0;

  Eigen::Isometry3d cameraToWorld(const maps::Pose2& body) const {
    const double c = std::cos(pitch), s = std::sin(pitch);
    const Eigen::Vector3d forward(std::cos(body.yaw) * c, std::sin(body.yaw) * c, -s);
    const Eigen::Vector3d right(std::sin(body.yaw), -std::cos(body.yaw), 0);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear().col(0) = right, t.linear().col(1) = forward.cross(right), t.linear().col(2) = forward;  // x right, y down, z ahead
    t.translation() = Eigen::Vector3d(body.x, body.y, height);
    return t;
  }
};

HeadRig headRig(const WalkScenario& s) {
  const PerceptionSettings& p = s.perception;
  HeadRig rig;
  rig.camera.width = p.width, rig.camera.height = p.height;
  rig.camera.fx = rig.camera.fy = p.width / 2.0 / std::tan(p.field_of_view * std::numbers::pi / 360);
  rig.camera.cx = (p.width - 1) / 2.0, rig.camera.cy = (p.height - 1) / 2.0;
  rig.height = s.robot.cameraHeight("a sensor on the head (perception: " + p.type + ")"), rig.pitch = p.pitch * std::numbers::pi / 180;
  return rig;
}

// The mosaic cells the latest view covered, by the mosaic's own cell-to-pixel map
// (as floor_warp decides it: in front of the camera, inside the frame).
cv::Mat cellsInView(const maps::GridGeometry& g, const geometry::CameraModel& k, const Eigen::Matrix3d& cell_to_pixel) {
  cv::Mat view(g.rows, g.cols, CV_8U, cv::Scalar(0));
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      const Eigen::Vector3d p = cell_to_pixel * Eigen::Vector3d(c, r, 1);
      if (p.z() <= 0) continue;
      const double u = p.x() / p.z(), v = p.y() / p.z();
      if (u >= 0 && v >= 0 && u <= k.width - 1 && v <= k.height - 1) view.at<std::uint8_t>(r, c) = 255;
    }
  return view;
}

// Shared by both sensors: the world's models, the frame clock, pose and scoring hooks.
class HeadSensorSim : public WalkPerception {
 public:
  HeadSensorSim(gpu::Context& context, const WalkScenario& s, const std::vector<maps::Obstacle>& obstacles, const maps::GridGeometry& grid,
                unsigned outputs)
      : settings_(s.perception),
        rig_(headRig(s)),
        grid_(grid),
        renderer_(context, {rig_.camera.width, rig_.camera.height, outputs}),
        rng_(settings_.seed),
        period_(1.0 / settings_.fps) {
    if (s.terrain.scene.empty()) {
      fixed_.push_back({renderer_.addModel(floorModel(s.map_min, s.map_max)), Eigen::Isometry3d::Identity(), kFloorId});
    } else {  // the scene's own floor and terrain
      const render::Scene scene = render::loadScene(s.terrain.scene);
      std::vector<int> models;
      for (const render::Model& m : scene.models) models.push_back(renderer_.addModel(m));
      for (const render::SceneObject& o : scene.objects)
        fixed_.push_back({models[std::size_t(o.model)], o.world_T_object, kSceneId + o.id});
    }
    for (const maps::Obstacle& o : obstacles) obstacle_models_.push_back(renderer_.addModel(obstacleModel(o)));
  }

  void observe(double from, double to, const std::function<WorldView(double)>& world) override {
    bool any = false;
    WorldView last;
    for (long k = long(std::floor(from / period_)) + 1; double(k) * period_ <= to + 1e-9; ++k) {
      const auto start = std::chrono::steady_clock::now();
      last = world(double(k) * period_);
      view_ = rig_.cameraToWorld(last.robot);
      sense(render(last));
      ++accuracy_.frames;
      accuracy_.frame_seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      any = true;
    }
    if (any) {
      updateTerrain();
      score(last);
    }
  }

  std::vector<maps::Obstacle> obstacles(bool) const override { return {}; }
  const maps::GridMap* terrain() const override { return terrain_ ? &*terrain_ : nullptr; }
  std::optional<maps::Pose2> robot() const override { return std::nullopt; }
  std::optional<Eigen::Vector2d> goal() const override { return std::nullopt; }
  const PerceptionAccuracy& accuracy() const override { return accuracy_; }
  // Out of sight unless every corner is in the latest view, 4 pixels in from its edge.
  bool hides(const maps::Polygon& region, const WorldView&) const override {
    const Eigen::Isometry3d w2c = view_.inverse();
    const geometry::CameraModel& k = rig_.camera;
    for (const Eigen::Vector2d& p : region) {
      const Eigen::Vector3d c = w2c * Eigen::Vector3d(p.x(), p.y(), 0);
      if (c.z() <= 0) return true;
      const double u = k.fx * c.x() / c.z() + k.cx, v = k.fy * c.y() / c.z() + k.cy;
      if (u < 4 || v < 4 || u > k.width - 5 || v > k.height - 5) return true;
    }
    return false;
  }

 protected:
  render::RenderResult render(const WorldView& w) {
    std::vector<render::Instance> instances = fixed_;
    for (std::size_t i = 0; i < obstacle_models_.size() && i < w.obstacles->size(); ++i)
      instances.push_back({obstacle_models_[i], placed((*w.obstacles)[i].poseAt(w.time)), kObstacleId + std::uint32_t(i)});
    const render::PerspectiveView view{rig_.camera, view_.inverse(), 0.05, 20.0};
    return renderer_.render(view, instances);
  }
  // One frame's pixels into the sensor's map.
  virtual void sense(const render::RenderResult& frame) = 0;
  // The planner's terrain from the map, after the frames of one observe().
  virtual void updateTerrain() = 0;
  // The map against the truth, after the frames of one observe().
  virtual void score(const WorldView& w) = 0;

  PerceptionSettings settings_;
  HeadRig rig_;
  maps::GridGeometry grid_;
  render::Renderer renderer_;
  cv::RNG rng_;
  double period_;
  Eigen::Isometry3d view_ = Eigen::Isometry3d::Identity();  // camera to world, latest frame
  std::optional<maps::GridMap> terrain_;
  PerceptionAccuracy accuracy_;

 private:
  std::vector<render::Instance> fixed_;
  std::vector<int> obstacle_models_;
};

class HeadCameraSim final : public HeadSensorSim {
 public:
  HeadCameraSim(gpu::Context& context, const WalkScenario& s, const std::vector<maps::Obstacle>& obstacles, const maps::GridGeometry& grid,
                const WorldView& first)
      : HeadSensorSim(context, s, obstacles, grid, render::kRenderColour) {
    view_ = rig_.cameraToWorld(first.robot);
    mosaic_.emplace(context, grid_, rig_.camera, floorRange(first));
  }

 private:
  cv::Mat gray(const render::RenderResult& r) {
    const cv::Mat rgba(r.height, r.width, CV_8UC4, const_cast<std::uint8_t*>(r.rgba.data()));
    cv::Mat g;
    cv::cvtColor(rgba, g, cv::COLOR_RGBA2GRAY);
    addSensorNoise(g, settings_.noise, rng_);
    return g;
  }

  // The floor's gray levels in the first view, widened by three noise sigmas: what
  // the mosaic takes for floor, as the overhead camera's colour classes are sampled a
  // priori. Floor pixels are those whose ray meets the floor 2 cm or more outside
  // every obstacle (edges blend), from the known pose: no object-id image to read
  // back every frame for the one that needs it.
  perception::FloorObstacleOptions floorRange(const WorldView& first) {
    const cv::Mat g = gray(render(first));
    std::vector<maps::Polygon> obstacles;
    for (const maps::Obstacle& o : *first.obstacles)
      for (const maps::ObstaclePiece& piece : o.pieces) obstacles.push_back(maps::grown(maps::transformed(piece.outline, o.poseAt(first.time)), 0.02));
    const geometry::CameraModel& k = rig_.camera;
    const Eigen::Vector3d centre = view_.translation();
    std::vector<int> floor;
    for (int v = 0; v < k.height; ++v)
      for (int u = 0; u < k.width; ++u) {
        const Eigen::Vector3d ray = view_.linear() * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1);
        if (ray.z() >= 0) continue;  // at or above the horizon
        const Eigen::Vector2d p = (centre + ray * (-centre.z() / ray.z())).head<2>();
        if (std::none_of(obstacles.begin(), obstacles.end(), [&](const maps::Polygon& o) { return maps::contains(o, p); }))
          floor.push_back(g.at<std::uint8_t>(v, u));
      }
    if (floor.size() < 100) throw InputError("head camera", "floor", "shows fewer than 100 floor pixels in the first view; is it pitched down?");
    std::sort(floor.begin(), floor.end());
    const double spread = 3 * settings_.noise;
    perception::FloorObstacleOptions o;
    o.floor_low = std::uint8_t(std::clamp(floor[floor.size() / 1000] - spread, 0.0, 255.0));
    o.floor_high = std::uint8_t(std::clamp(floor[floor.size() - 1 - floor.size() / 1000] + spread, 0.0, 255.0));
    o.open_radius = settings_.open_radius;
    return o;
  }

  void sense(const render::RenderResult& frame) override {
    const cv::Mat g = gray(frame);
    mosaic_->add({g.data, std::size_t(g.total())}, view_.inverse());
  }

  void updateTerrain() override { terrain_ = mosaic_->occupancyMap(); }

  void score(const WorldView& w) override {
    cv::Mat truth(grid_.rows, grid_.cols, CV_8U, cv::Scalar(0));
    constexpr int kShift = 4;  // sub-cell vertices for fillConvexPoly
    for (const maps::Obstacle& o : *w.obstacles)
      for (const maps::ObstaclePiece& piece : o.pieces) {
        std::vector<cv::Point> cells;
        for (const Eigen::Vector2d& p : maps::transformed(piece.outline, o.poseAt(w.time))) {
          const Eigen::Vector2d c = (p - grid_.origin) / grid_.resolution - Eigen::Vector2d::Constant(0.5);
          cells.emplace_back(int(std::lround(c.x() * (1 << kShift))), int(std::lround(c.y() * (1 << kShift))));
        }
        cv::fillConvexPoly(truth, cells, cv::Scalar(255), cv::LINE_8, kShift);
      }
    cv::Mat inside, near;
    cv::erode(truth, inside, cv::Mat());
    cv::dilate(truth, near, cv::Mat());
    const cv::Mat view = cellsInView(grid_, rig_.camera, mosaic_->cellToPixel());
    const perception::MaskView marked = mosaic_->obstacles();
    PerceptionAccuracy& a = accuracy_;
    for (int r = 0; r < grid_.rows; ++r)
      for (int c = 0; c < grid_.cols; ++c) {
        if (!view.at<std::uint8_t>(r, c)) continue;
        const bool m = marked.data[std::size_t(r) * marked.stride + std::size_t(c)] != 0;
        ++a.view_cells;
        if (inside.at<std::uint8_t>(r, c)) ++a.obstacle_cells, a.obstacle_cells_missed += !m;
        if (m && !near.at<std::uint8_t>(r, c)) ++a.false_obstacle_cells;
      }
  }

  std::optional<perception::FloorMosaic> mosaic_;
};

class RangeSensorSim final : public HeadSensorSim {
 public:
  RangeSensorSim(gpu::Context& context, const WalkScenario& s, const std::vector<maps::Obstacle>& obstacles, const maps::GridMap& terrain)
      : HeadSensorSim(context, s, obstacles, terrain.geometry(), render::kRenderDepth), truth_(terrain) {
    maps::RangeHeightOptions o;
    o.max_range = s.perception.max_range;
    heights_.emplace(context, grid_, rig_.camera, o);
  }

 private:
  void sense(const render::RenderResult& frame) override {
    maps::DepthImage d{frame.width, frame.height, frame.depth};
    for (float& z : d.depth)
      if (std::isfinite(z)) z = std::max(0.0f, z + float(rng_.gaussian(settings_.depth_noise)));
      else z = 0;  // no return
    heights_->add(d, view_);
  }

  // Cells never seen: the highest seen cell within two cells (holes between the
  // sensor's rays), else the floor - unknown ground is taken as flat until seen.
  void updateTerrain() override {
    seen_ = heights_->heights();
    const maps::GridMap::Layer& h = seen_->layer(maps::kHeight);
    maps::GridMap map(grid_.resolution, grid_.origin, grid_.rows, grid_.cols);
    maps::GridMap::Layer& out = map.add(maps::kHeight, 0.0f);
    map.add(maps::kOccupancy, 0.0f);
    for (int r = 0; r < grid_.rows; ++r)
      for (int c = 0; c < grid_.cols; ++c) {
        if (std::isfinite(h(r, c))) {
          out(r, c) = h(r, c);
          continue;
        }
        float best = -std::numeric_limits<float>::infinity();
        for (int dr = -2; dr <= 2; ++dr)
          for (int dc = -2; dc <= 2; ++dc) {
            const int rr = r + dr, cc = c + dc;
            if (rr >= 0 && cc >= 0 && rr < grid_.rows && cc < grid_.cols && std::isfinite(h(rr, cc))) best = std::max(best, h(rr, cc));
          }
        out(r, c) = std::isfinite(best) ? best : 0.0f;
      }
    terrain_ = std::move(map);
  }

  // The seen cells against the true terrain, but for cells beside a step of it (a
  // cell's width off there is a riser's height off): the run's final map counts.
  void score(const WorldView&) override {
    const maps::GridMap::Layer& h = seen_->layer(maps::kHeight);
    const maps::GridMap::Layer& t = truth_.layer(maps::kHeight);
    accuracy_.height_errors.clear();
    for (int r = 1; r + 1 < grid_.rows; ++r)
      for (int c = 1; c + 1 < grid_.cols; ++c) {
        if (!std::isfinite(h(r, c))) continue;
        const auto block = t.block(r - 1, c - 1, 3, 3);
        if (block.maxCoeff() - block.minCoeff() > 0.01f) continue;
        accuracy_.height_errors.push_back(std::abs(double(h(r, c)) - double(t(r, c))));
      }
  }

  const maps::GridMap& truth_;
  std::optional<maps::GpuRangeHeightMap> heights_;
  std::optional<maps::GridMap> seen_;
};

}  // namespace

std::unique_ptr<WalkPerception> makeHeadSensorSim(gpu::Context& context, const WalkScenario& s, const std::vector<maps::Obstacle>& obstacles,
                                                  const maps::GridMap& terrain, const WorldView& first) {
  if (s.perception.type == "head-camera-homography") return std::make_unique<HeadCameraSim>(context, s, obstacles, terrain.geometry(), first);
  if (s.perception.type == "range-sensor") return std::make_unique<RangeSensorSim>(context, s, obstacles, terrain);
  throw InputError(s.path, "perception.type", "'" + s.perception.type + "' is not a sensor on the robot's head");
}

}  // namespace sensable::bench
