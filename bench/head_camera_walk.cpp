#include "bench/head_camera_walk.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <deque>
#include <optional>
#include <random>

#include "bench/sim_world.h"
#include "engine/core/error.h"
#include "engine/render/renderer.h"
#include "engine/render/scene.h"
#include "engine/track/tracker.h"
#include "planners/perception/torso_view_cost.h"
#include "planners/perception/view_task.h"
#include "robots/foot_localiser.h"
#include "robots/head_servo.h"

namespace sensable::bench {
namespace {

constexpr double kDegrees = EIGEN_PI / 180;
constexpr double kClimbed = 0.02;    // metres above the start's ground: on a step
constexpr double kStandAfter = 0.5;  // seconds the robot stands, watching, after the last step

// The head frame (x forward, y left, z up) to the camera's optical frame (x right,
// y down, z forward).
Eigen::Matrix3d headToOptical() {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, -1, 0);
  r.col(1) = Eigen::Vector3d(0, 0, -1);
  r.col(2) = Eigen::Vector3d(1, 0, 0);
  return r;
}

// The torso over the feet at a moment of a step: it moves from between the old feet
// to between the new ones (smoothly, as the weight shifts) and leans over the
// stance foot mid-step.
struct TorsoAt {
  maps::Pose2 pose;
  double ground = 0;
};

TorsoAt torsoDuringStep(const planners::Foothold& stance, const planners::Foothold& from, const planners::Foothold& to, double phase,
                        double sway) {
  const double s = phase * phase * (3 - 2 * phase);
  const maps::Pose2 before = planners::torsoBetween(stance, from), after = planners::torsoBetween(stance, to);
  const double yaw = before.yaw + s * maps::wrapAngle(after.yaw - before.yaw);
  Eigen::Vector2d at = (1 - s) * before.position() + s * after.position();
  const Eigen::Vector2d lean = stance.pose.position() - at;
  if (lean.norm() > 1e-6) at += sway * std::sin(EIGEN_PI * phase) * lean.normalized();
  return {{at.x(), at.y(), yaw}, (stance.z + (1 - s) * from.z + s * to.z) / 2};
}

Eigen::Isometry3d worldTCamera(const TorsoAt& torso, double camera_height, const visibility::HeadAngles& head) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(torso.pose.x, torso.pose.y, torso.ground + camera_height);
  t.linear() = (Eigen::AngleAxisd(torso.pose.yaw + head.yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(-head.pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix() *
               headToOptical();
  return t;
}

// The yaw and pitch that would centre `point` (camera frame), relative to the gaze.
visibility::HeadAngles offsetTo(const Eigen::Vector3d& point) {
  return {std::atan2(-point.x(), point.z()), std::atan2(-point.y(), std::hypot(point.x(), point.z()))};
}

cv::Mat grey(const render::RenderResult& image, double noise, cv::RNG& rng) {
  cv::Mat g;
  cv::cvtColor(cv::Mat(image.height, image.width, CV_8UC4, const_cast<std::uint8_t*>(image.rgba.data())), g, cv::COLOR_RGBA2GRAY);
  addSensorNoise(g, noise, rng);
  return g;
}

}  // namespace

HeadCameraWalk walkWithHeadCamera(gpu::Context& context, const render::Scene& scene, const planners::ViewCosts& view,
                                  const planners::Stance& start, const std::vector<planners::PlannedStep>& steps,
                                  const HeadCameraWalkOptions& options) {
  if (steps.empty()) throw InputError("head camera walk", "plan", "has no steps");
  // The plan's steps as commands relative to the stance foot: taken as planned,
  // wherever the robot believes it stands.
  return walkWithHeadCamera(
      context, scene, view, start,
      [&steps, &start](std::size_t k, const planners::Stance& believed) -> std::optional<planners::PlannedStep> {
        if (k >= steps.size()) return std::nullopt;
        const planners::Foothold& planned_stance = k == 0 ? start.stanceFoot() : steps[k - 1].foothold;
        planners::PlannedStep next = steps[k];
        next.foothold.pose = believed.stanceFoot().pose.compose(planned_stance.pose.relative(steps[k].foothold.pose));
        return next;
      },
      options);
}

HeadCameraWalk walkWithHeadCamera(gpu::Context& context, const render::Scene& scene, const planners::ViewCosts& view,
                                  const planners::Stance& start, const StepSource& next_step, const HeadCameraWalkOptions& o) {
  if (o.width < 32 || o.height < 24 || !(o.fps > 0)) throw InputError("head camera walk", "options", "need a frame of 32 x 24 or more and fps > 0");
  const robots::RobotModel& robot = view.robot();
  const double camera_height = robot.cameraHeight("the head camera walk");
  robots::HeadServo servo(robots::servoOptions(robot.headModel("the head camera walk")));
  geometry::CameraModel camera = view.camera();
  const double scale = double(o.width) / camera.width;
  camera.width = o.width, camera.height = o.height;
  camera.fx *= scale, camera.fy *= scale, camera.cx = (camera.cx + 0.5) * scale - 0.5, camera.cy = (camera.cy + 0.5) * scale - 0.5;

  // The renderer sees the whole scene; the tracker follows the target and knows the
  // rest as occluders (the robot's map).
  render::Renderer renderer(context, {o.width, o.height, render::kRenderColour});
  std::vector<render::Instance> instances;
  for (const auto& object : scene.objects)
    instances.push_back({renderer.addModel(scene.models[std::size_t(object.model)]), object.world_T_object, object.id});
  const render::SceneObject& target = scene.objects[std::size_t(view.target())];
  std::vector<render::Model> occluders;
  std::vector<Eigen::Isometry3d> world_T_occluder;
  for (const auto& object : scene.objects)
    if (&object != &target) occluders.push_back(scene.models[std::size_t(object.model)]), world_T_occluder.push_back(object.world_T_object);
  const Eigen::Vector3d aim_in_object = target.world_T_object.inverse() * view.aim();

  const planners::Foothold first_swing = start.swingFoot();
  const TorsoAt first = torsoDuringStep(start.stanceFoot(), first_swing, first_swing, 0, 0);
  {
    Eigen::Isometry3d world_T_torso = Eigen::Isometry3d::Identity();
    world_T_torso.translation() = Eigen::Vector3d(first.pose.x, first.pose.y, first.ground + camera_height);
    world_T_torso.linear() = Eigen::AngleAxisd(first.pose.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    servo = robots::HeadServo(robots::servoOptions(*robot.head), visibility::headAnglesTo(world_T_torso, view.aim()));
  }
  track::TrackerConfig config;
  config.camera = camera;
  const Eigen::Isometry3d first_cam_T_world = worldTCamera(first, camera_height, servo.angles()).inverse();
  track::Tracker tracker(context, config, {{target.name, scene.models[std::size_t(target.model)], first_cam_T_world * target.world_T_object}},
                         occluders);
  const auto occlusion = view.terms({planners::ViewTerm::Occlusion}).front();
  const auto& occlusion_term = static_cast<const planners::TorsoViewCost&>(*occlusion);

  // The walk as it happens: truth[k] is the foot step k pushes off (truth[0] the
  // start's stance foot), truth[k + 1] where step k truly lands; commanded[k] the
  // step as the robot took it, relative to its stance foot. Each lands off by a
  // little: the slip the robot cannot sense.
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> off(0, o.landing_sd), turn(0, o.landing_yaw_sd * kDegrees);
  std::vector<planners::Foothold> truth{start.stanceFoot()};
  std::vector<maps::Pose2> commanded;
  std::vector<double> step_start, step_duration;

  // What the robot believes: the foot it stands on, as localised or reckoned. Its
  // kinematics give the camera-to-foot transform exactly (the true one here); from
  // step to step it reckons along the commanded step.
  robots::FootLocaliser localiser({2.0, o.min_confidence, 0.0});
  maps::Pose2 estimate = start.stanceFoot().pose;
  std::size_t estimate_foot = 0;  // which of truth[] the estimate is of
  auto reckon = [&](std::size_t to) {
    while (estimate_foot < to) estimate = estimate.compose(commanded[estimate_foot]), ++estimate_foot;
  };
  auto believedStance = [&](std::size_t k) {
    planners::Stance b;
    planners::Foothold stance = truth[k], swing = k == 0 ? first_swing : truth[k - 1];
    stance.pose = estimate;
    swing.pose = k == 0 ? estimate.compose(start.stanceFoot().pose.relative(first_swing.pose)) : estimate.compose(commanded[k - 1].relative(maps::Pose2{}));
    (stance.foot == robots::Foot::Left ? b.left : b.right) = stance;
    (swing.foot == robots::Foot::Left ? b.left : b.right) = swing;
    b.next_swing = swing.foot;
    b.time = k == 0 ? 0 : step_start[k - 1] + step_duration[k - 1];
    return b;
  };
  // Decides step k at the moment it starts; false when the walk is over.
  auto decide = [&](std::size_t k, double now) {
    reckon(k);
    const std::optional<planners::PlannedStep> next = next_step(k, believedStance(k));
    if (!next) return false;
    const maps::Pose2 relative = estimate.relative(next->foothold.pose);
    planners::Foothold landed = next->foothold;
    landed.pose = truth[k].pose.compose(relative).compose({off(rng), off(rng), turn(rng)});
    commanded.push_back(relative);
    truth.push_back(landed);
    step_start.push_back(now);
    step_duration.push_back(next->duration > 0 ? next->duration : robot.step_duration);
    return true;
  };
  struct Pending {
    double arrival;
    track::ObjectResult result;
    visibility::HeadAngles head;  // at capture
  };
  std::deque<Pending> pending;
  std::vector<robots::SwaySample> kinematic_sway, vision_sway;
  std::optional<double> delay;  // estimated once; until then no vision estimate is used
  // A point's bearing across the image (radians): the sway moves it, and the tracker
  // measures it far better than the depth.
  auto bearing = [](const Eigen::Vector3d& p) { return std::atan2(p.x(), p.z()); };

  HeadCameraWalk walk;
  cv::RNG noise(int(o.seed));
  const double period = 0.01, frame_period = 1 / o.fps;
  double next_frame = 0, confidence_sum = 0;
  bool walking = decide(0, 0);
  if (!walking) throw InputError("head camera walk", "plan", "has no steps");
  std::size_t step = 0;
  planners::Foothold from = first_swing;  // the swing foot's true place before the step
  double end = step_start[0] + step_duration[0] + kStandAfter;
  for (long tick = 0;; ++tick) {
    const double t = double(tick) * period;
    if (t > end + o.vision_delay + 1e-9) break;
    // A landing: the next step is decided there, from what the robot believes.
    if (walking && t >= step_start[step] + step_duration[step] - 1e-9) {
      if (decide(step + 1, t)) {
        from = truth[step];
        ++step;
        end = step_start[step] + step_duration[step] + kStandAfter;
      } else {
        walking = false;
      }
    }
    const double phase = std::clamp((t - step_start[step]) / step_duration[step], 0.0, 1.0);
    // Standing on the last landing once it is down; else on the step's stance foot.
    const std::size_t foot = !walking && phase >= 1 ? step + 1 : step;
    const TorsoAt torso = torsoDuringStep(truth[step], from, truth[step + 1], phase, o.sway);
    const Eigen::Isometry3d cam_T_world = worldTCamera(torso, camera_height, servo.angles()).inverse();
    const Eigen::Isometry3d cam_T_foot = cam_T_world * placed(truth[foot].pose, truth[foot].z);
    localiser.addKinematics(t, cam_T_foot, long(foot));
    reckon(foot);
    // The sway as the kinematics predict it: the aim point's bearing in the image, from
    // the believed foot and the map's landmark.
    if (!delay) kinematic_sway.push_back({t, bearing(cam_T_foot * placed(estimate, truth[foot].z).inverse() * view.aim())});

    // Results arriving now: the servo's aim (eqs. 8.5-8.6, from the head angles of the
    // capture) and, once the delay is known, the foot of the capture time.
    while (!pending.empty() && pending.front().arrival <= t + 1e-9) {
      const Pending p = pending.front();
      pending.pop_front();
      if (p.result.state == track::TrackState::Lost) continue;
      const Eigen::Vector3d seen_aim = p.result.cam_T_obj * aim_in_object;
      const visibility::HeadAngles offset = offsetTo(seen_aim);
      servo.aimAt({p.head.yaw + offset.yaw, p.head.pitch + offset.pitch});
      if (!delay) vision_sway.push_back({t, bearing(seen_aim)});
      if (!delay && t >= o.delay_window) {
        // A sway period is two steps.
        const double sway_period = 2 * robot.step_duration;
        delay = robots::swayDelay(robots::detrended(kinematic_sway, sway_period), robots::detrended(vision_sway, sway_period), o.max_delay);
        if (delay) localiser.setDelay(*delay), walk.estimated_delay = *delay;
      }
      if (!delay) continue;
      const auto located = localiser.localise(t, target.world_T_object, p.result.cam_T_obj, p.result.confidence);
      if (!located) continue;
      const Eigen::Vector3d x_axis = located->map_T_foot.linear().col(0);
      estimate = {located->map_T_foot.translation().x(), located->map_T_foot.translation().y(), std::atan2(x_axis.y(), x_axis.x())};
      estimate_foot = std::size_t(located->foot);
      reckon(foot);
    }

    if (t + 1e-9 >= next_frame && t <= end + 1e-9) {
      next_frame += frame_period;
      for (std::size_t k = 0; k < occluders.size(); ++k) tracker.setOccluderPose(k, cam_T_world * world_T_occluder[k]);
      const render::RenderResult image = renderer.render(render::PerspectiveView{camera, cam_T_world, 0.02, 50}, instances);
      const cv::Mat frame = grey(image, o.noise, noise);
      const track::ObjectResult result = tracker.track({frame.data, frame.total()}, t).front();
      pending.push_back({t + o.vision_delay, result, servo.angles()});
      HeadCameraFrame f;
      f.time = t;
      f.confidence = result.confidence, f.nodes = result.nodes;
      f.aim_error = (result.cam_T_obj * aim_in_object - cam_T_world * view.aim()).norm();
      f.lost = result.state == track::TrackState::Lost || f.aim_error > o.lost_error;
      f.climbing = truth[step].z > start.stanceFoot().z + kClimbed || (phase > 0 && truth[step + 1].z > start.stanceFoot().z + kClimbed);
      f.occlusion = occlusion_term.torsoCost(torso.pose.position(), torso.ground);
      f.head_yaw = servo.angles().yaw, f.head_pitch = servo.angles().pitch;
      f.true_foot = truth[foot].pose, f.estimated_foot = estimate;
      confidence_sum += f.confidence;
      walk.lost_frames += f.lost;
      walk.lost_before_climb += f.lost && !f.climbing;
      walk.frames.push_back(f);
    }
    servo.step();
  }
  walk.mean_confidence = walk.frames.empty() ? 0 : confidence_sum / double(walk.frames.size());
  reckon(truth.size() - 1);
  walk.final_foot_error = (estimate.position() - truth.back().pose.position()).norm();
  walk.steps = int(commanded.size());
  walk.final_feet = {truth[truth.size() - 2], truth.back()};
  return walk;
}

}  // namespace sensable::bench
