#include "bench/overhead_camera_sim.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "bench/sim_world.h"
#include "engine/core/error.h"
#include "engine/perception/overhead_perception.h"
#include "engine/render/camera_image.h"
#include "engine/render/renderer.h"
#include "engine/render/shapes.h"

namespace sensable::bench {
namespace {

using perception::ColourClass;

// Object ids of the rendered instances; obstacles count up from kObstacleId.
enum : std::uint32_t { kFloorId = 1, kBodyId = 2, kFrontId = 3, kBackId = 4, kGoalId = 5, kObstacleId = 100 };
// Colour class indices (mask bits), as the localiser is told.
enum : int { kFrontClass = 0, kBackClass = 1, kGoalClass = 2, kObstacleClass = 3 };

constexpr double kMarkerOffset = 0.10, kMarkerRadius = 0.06, kGoalRadius = 0.10;

// The camera over the middle of the map, image x along world x and image y against
// world y, its focal length the largest that shows the whole map at the robot's
// height (so its backpack markers stay in view at the map's edge), with 3 % to spare.
struct Rig {
  geometry::CameraModel camera;
  Eigen::Isometry3d world_to_camera;
};

Rig overheadRig(const WalkScenario& s) {
  const PerceptionSettings& p = s.perception;
  const Eigen::Vector2d centre = (s.map_min + s.map_max) / 2, extent = (s.map_max - s.map_min) * 1.03;
  Rig rig;
  rig.camera.width = p.width, rig.camera.height = p.height;
  rig.camera.fx = rig.camera.fy = std::min(p.width / extent.x(), p.height / extent.y()) * (p.camera_height - p.body_height - 0.01);
  rig.camera.cx = (p.width - 1) / 2.0, rig.camera.cy = (p.height - 1) / 2.0;
  rig.camera.distortion = p.distortion;
  Eigen::Isometry3d camera_to_world = Eigen::Isometry3d::Identity();
  camera_to_world.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  camera_to_world.translation() = Eigen::Vector3d(centre.x(), centre.y(), p.camera_height);
  rig.world_to_camera = camera_to_world.inverse();
  return rig;
}

class OverheadCameraSim final : public WalkPerception {
 public:
  OverheadCameraSim(gpu::Context& context, const WalkScenario& s, const std::vector<maps::Obstacle>& obstacles, const WorldView& first)
      : settings_(s.perception), rig_(overheadRig(s)), warp_(rig_.camera), pinhole_(warp_.renderCamera(rig_.camera)),
        renderer_(context, {pinhole_.width, pinhole_.height, render::kRenderColour | render::kRenderObjectId}),
        rng_(settings_.seed), period_(1.0 / settings_.fps) {
    addModels(s, obstacles);
    perception::OverheadPerceptionConfig config;
    config.segmenter = {settings_.width, settings_.height, sampleClasses(first), settings_.open_radius, settings_.close_radius};
    perception::OverheadLocaliserConfig& l = config.localiser;
    l.camera = rig_.camera, l.world_to_camera = rig_.world_to_camera;
    l.robot_front = kFrontClass, l.robot_back = kBackClass, l.goal = kGoalClass, l.obstacles = {kObstacleClass};
    l.marker_height = settings_.body_height;
    l.marker_separation = 2 * kMarkerOffset;
    // A little larger than the body as drawn: its edge pixels blend with the floor.
    l.body_half_length = settings_.body_half_length + 0.03, l.body_half_width = settings_.body_half_width + 0.03;
    l.body_height = settings_.body_height;
    l.tracker.top = settings_.obstacle_height;
    // The simulated movers keep their rates, as the thesis's motor-driven blades do.
    // The tracker's default (0.3 rad/s^2, for obstacles that may change pace) leaves
    // 1-2 deg/s of noise on a blade's rate, 2-3 cm at its tip after the 4 s a plan is
    // checked over; this leaves a quarter of it.
    l.tracker.angular_acceleration_sigma = 0.05;
    // A blob's centroid is good to a fraction of a pixel; a pixel's size on the floor:
    const double pixel = settings_.camera_height / rig_.camera.fx;
    l.tracker.position_sigma = std::max(0.003, pixel);
    // Two pixels, which the colour thresholds at blended edges and the opening at
    // corners take off a marker, and the centimetre the feet's placement may be off.
    l.tracker.outline_margin = 2 * pixel + 0.01;
    pipeline_ = std::make_unique<perception::OverheadPerception>(context, config);
  }

  void observe(double from, double to, const std::function<WorldView(double)>& world) override {
    for (long k = long(std::floor(from / period_)) + 1; double(k) * period_ <= to + 1e-9; ++k) {
      const auto start = std::chrono::steady_clock::now();
      const WorldView view = world(double(k) * period_);
      const perception::OverheadObservation seen = pipeline_->update(view.time, frame(view, nullptr));
      score(view, seen);
      accuracy_.frame_seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      now_ = view.time;
    }
  }

  std::vector<maps::Obstacle> obstacles(bool velocities) const override {
    return standing(pipeline_->localiser().tracker().obstacles(), velocities);
  }
  std::vector<maps::Obstacle> seenObstacles(bool velocities) const override {
    return standing(pipeline_->localiser().tracker().obstacles(0.0), velocities);
  }
  std::optional<maps::Pose2> robot() const override { return robot_; }
  std::optional<Eigen::Vector2d> goal() const override { return goal_; }
  const PerceptionAccuracy& accuracy() const override { return accuracy_; }
  bool hides(const maps::Polygon& region, const WorldView& w) const override {
    return maps::intersects(pipeline_->localiser().hiddenFloor(w.robot), region);
  }

 private:
  // Without `velocities`: every obstacle where it is now, standing still.
  std::vector<maps::Obstacle> standing(std::vector<maps::Obstacle> obstacles, bool velocities) const {
    if (!velocities)
      for (maps::Obstacle& o : obstacles) o.pose = o.poseAt(now_), o.velocity.setZero(), o.angular_velocity = 0;
    return obstacles;
  }

  void addModels(const WalkScenario& s, const std::vector<maps::Obstacle>& obstacles) {
    floor_model_ = renderer_.addModel(floorModel(s.map_min, s.map_max));
    const float top = float(settings_.body_height);
    body_model_ = renderer_.addModel(singleMesh(
        render::box({float(2 * settings_.body_half_length), float(2 * settings_.body_half_width), top}), {0.22f, 0.22f, 0.24f}, "body"));
    auto disc = [](double radius, const Eigen::Vector3f& rgb, const std::string& name) {
      return singleMesh(render::disc({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, float(radius), 32), rgb, name);
    };
    front_model_ = renderer_.addModel(disc(kMarkerRadius, {0.90f, 0.82f, 0.10f}, "front marker"));
    back_model_ = renderer_.addModel(disc(kMarkerRadius, {0.10f, 0.25f, 0.85f}, "back marker"));
    goal_model_ = renderer_.addModel(disc(kGoalRadius, {0.10f, 0.70f, 0.20f}, "goal marker"));
    for (const maps::Obstacle& o : obstacles) obstacle_models_.push_back(renderer_.addModel(obstacleModel(o)));
  }

  std::vector<render::Instance> instances(const WorldView& w) const {
    std::vector<render::Instance> out{{floor_model_, Eigen::Isometry3d::Identity(), kFloorId},
                                      {goal_model_, placed({w.goal.x(), w.goal.y(), 0}, 0.003), kGoalId},
                                      {body_model_, placed(w.robot), kBodyId}};
    const double top = settings_.body_height + 0.002;
    out.push_back({front_model_, placed(w.robot.compose({kMarkerOffset, 0, 0}), top), kFrontId});
    out.push_back({back_model_, placed(w.robot.compose({-kMarkerOffset, 0, 0}), top), kBackId});
    for (std::size_t i = 0; i < obstacle_models_.size() && i < w.obstacles->size(); ++i)
      out.push_back({obstacle_models_[i], placed((*w.obstacles)[i].poseAt(w.time)), kObstacleId + std::uint32_t(i)});
    return out;
  }

  // A UYVY frame of the world: rendered through the pinhole, distorted, noisy. With
  // `ids`, also each pixel's object id (nearest, through the same distortion).
  const std::vector<std::uint8_t>& frame(const WorldView& w, cv::Mat* ids) {
    const render::PerspectiveView view{pinhole_, rig_.world_to_camera, 0.05, 2 * settings_.camera_height};
    render::RenderResult r = renderer_.render(view, instances(w));
    const cv::Mat rgba(pinhole_.height, pinhole_.width, CV_8UC4, r.rgba.data());
    cv::Mat image;
    cv::cvtColor(rgba, image, cv::COLOR_RGBA2BGR);
    if (warp_.active) cv::remap(image, image, warp_.map_x, warp_.map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    addSensorNoise(image, settings_.noise, rng_);
    if (ids) {
      cv::Mat id_image(pinhole_.height, pinhole_.width, CV_32F);
      for (int i = 0; i < id_image.rows * id_image.cols; ++i) id_image.at<float>(i) = float(r.ids[std::size_t(i)]);
      if (warp_.active) cv::remap(id_image, id_image, warp_.map_x, warp_.map_y, cv::INTER_NEAREST, cv::BORDER_REPLICATE);
      *ids = id_image;
    }
    uyvy_ = render::toYuv(image, "uyvy");
    return uyvy_;
  }

  // Colour classes from the first frame: the pixels of each marker kind whose 5 x 5
  // neighbourhood is all that marker (edges blend with what is around them).
  std::vector<ColourClass> sampleClasses(const WorldView& first) {
    cv::Mat ids;
    const std::vector<std::uint8_t>& uyvy = frame(first, &ids);
    const std::array<const char*, 4> names{"robot_front", "robot_back", "goal", "obstacle"};
    std::array<std::vector<std::array<std::uint8_t, 3>>, 4> samples;
    auto classOf = [](float id) {
      const auto i = std::uint32_t(id);
      return i == kFrontId ? kFrontClass : i == kBackId ? kBackClass : i == kGoalId ? kGoalClass : i >= kObstacleId ? kObstacleClass : -1;
    };
    for (int y = 2; y + 2 < ids.rows; ++y)
      for (int x = 2; x + 2 < ids.cols; ++x) {
        const int k = classOf(ids.at<float>(y, x));
        if (k < 0) continue;
        bool inside = true;
        for (int dy = -2; dy <= 2 && inside; ++dy)
          for (int dx = -2; dx <= 2 && inside; ++dx) inside = classOf(ids.at<float>(y + dy, x + dx)) == k;
        if (!inside) continue;
        const std::uint8_t* pair = &uyvy[(std::size_t(y) * std::size_t(ids.cols) + std::size_t(x & ~1)) * 2];
        samples[std::size_t(k)].push_back({pair[x & 1 ? 3 : 1], pair[0], pair[2]});
      }
    std::vector<ColourClass> classes;
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (samples[k].size() < 20)
        throw InputError("overhead camera", names[k], "shows fewer than 20 clear pixels in the first frame; is it in view?");
      classes.push_back(perception::sampleColourClass(names[k], samples[k], 4.0));
    }
    return classes;
  }

  void score(const WorldView& w, const perception::OverheadObservation& seen) {
    PerceptionAccuracy& a = accuracy_;
    ++a.frames;
    robot_ = seen.robot;  // only this frame's sighting: the simulator dead-reckons between
    if (seen.robot) {
      a.robot_errors.push_back((seen.robot->position() - w.robot.position()).norm());
      a.robot_yaw_errors.push_back(std::abs(maps::wrapAngle(seen.robot->yaw - w.robot.yaw)));
    } else {
      ++a.robot_unseen;
    }
    if (seen.goal) {
      goal_ = seen.goal;
      a.goal_errors.push_back((*seen.goal - w.goal).norm());
    }
    // Each track against the true obstacles its footprint overlaps: one is its own
    // (position error); several are markers seen as one merged blob.
    const maps::ObstacleTracker& tracker = pipeline_->localiser().tracker();
    for (const maps::ObstacleTrack& t : tracker.tracks()) {
      if (!t.confirmed) continue;
      const maps::Polygon footprint = t.footprint();
      std::vector<const maps::Obstacle*> under;
      for (const maps::Obstacle& o : *w.obstacles)
        for (const maps::ObstaclePiece& piece : o.pieces)
          if (maps::intersects(footprint, maps::transformed(piece.outline, o.poseAt(w.time)))) {
            under.push_back(&o);
            break;
          }
      if (under.empty()) ++a.stray_tracks;
      if (under.size() > 1) ++a.merged_tracks;
      if (under.size() == 1 && t.whole) {  // a track only ever seen cut off has its centre elsewhere
        std::vector<Eigen::Vector2d> outline;
        for (const maps::ObstaclePiece& piece : under[0]->pieces)
          for (const Eigen::Vector2d& p : maps::transformed(piece.outline, under[0]->poseAt(w.time))) outline.push_back(p);
        a.obstacle_errors.push_back((maps::referencePoint(outline, t.state(2)) - t.state.head<2>()).norm());
      }
    }
    // Each true obstacle against the map's outlines that meet it: how far its corners
    // reach out of all of them.
    std::vector<maps::Polygon> covers;
    for (const maps::Obstacle& m : tracker.obstacles()) covers.push_back(maps::transformed(m.pieces.front().outline, m.poseAt(w.time)));
    // The experimenter moves markers in one jump, which a camera at 25 fps takes ten
    // frames to follow (the old track's misses, the new one's confirmation): those
    // frames are left out, and so are the first ten, while tracks are first confirmed.
    jumped_at_.resize(w.obstacles->size(), w.time), last_seen_.resize(w.obstacles->size());
    for (std::size_t i = 0; i < w.obstacles->size(); ++i) {
      const maps::Obstacle& o = (*w.obstacles)[i];
      if (a.frames > 1 && (o.pose.position() - last_seen_[i].position()).norm() > 1e-9) jumped_at_[i] = w.time;
      last_seen_[i] = o.pose;
    }
    for (std::size_t i = 0; i < w.obstacles->size(); ++i) {
      const maps::Obstacle& o = (*w.obstacles)[i];
      if (w.time - jumped_at_[i] < 10 * period_) continue;
      for (const maps::ObstaclePiece& piece : o.pieces) {
        const maps::Polygon truth = maps::transformed(piece.outline, o.poseAt(w.time));
        const maps::Polygon& hidden = pipeline_->localiser().body();
        const bool in_view = hidden.empty() || !maps::intersects(hidden, truth);
        std::vector<const maps::Polygon*> meeting;
        for (const maps::Polygon& c : covers)
          if (maps::intersects(c, truth)) meeting.push_back(&c);
        if (!meeting.empty()) (in_view ? a.outline_shortfalls : a.hidden_outline_shortfalls).push_back(shortfall(truth, meeting));
        else ++(in_view ? a.missed_obstacles : a.hidden_missed_obstacles);
      }
    }
  }

  PerceptionSettings settings_;
  Rig rig_;
  render::LensWarp warp_;
  geometry::CameraModel pinhole_;
  render::Renderer renderer_;
  cv::RNG rng_;
  double period_;
  int floor_model_ = -1, body_model_ = -1, front_model_ = -1, back_model_ = -1, goal_model_ = -1;
  std::vector<int> obstacle_models_;
  std::unique_ptr<perception::OverheadPerception> pipeline_;
  std::vector<std::uint8_t> uyvy_;
  std::optional<maps::Pose2> robot_;
  std::optional<Eigen::Vector2d> goal_;
  double now_ = 0;
  PerceptionAccuracy accuracy_;
  std::vector<double> jumped_at_;        // per true obstacle, when the experimenter last moved it
  std::vector<maps::Pose2> last_seen_;   // its pose (at time 0) in the last frame
};

}  // namespace

std::unique_ptr<WalkPerception> makeOverheadCameraSim(gpu::Context& context, const WalkScenario& scenario,
                                                      const std::vector<maps::Obstacle>& obstacles, const WorldView& first) {
  return std::make_unique<OverheadCameraSim>(context, scenario, obstacles, first);
}

}  // namespace sensable::bench
