#pragma once
// The closed loop of thesis §8.3-8.8 along a footstep plan: the robot walks the plan
// (each foot lands a little off where it was planned, as a real one does, and the
// torso sways over the stance foot), its head camera renders the scene at 30 Hz from
// the torso 1.4 m up, turned by the head servo at 100 Hz, and the real edge tracker
// follows the target in those frames. The servo's aims come from the tracked pose
// (eqs. 8.5-8.6), which arrives late. The foot the robot stands on is localised from
// the tracked target (thesis §6.10, robots/foot_localiser.h) with the kinematics of
// the frame's capture time, the delay found from the sway; without a confident track
// it is reckoned from the last estimate along the planned steps.
#include <Eigen/Geometry>

#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "planners/footstep/footstep_types.h"

namespace sensable::gpu {
class Context;
}
namespace sensable::render {
struct Scene;
}
namespace sensable::planners {
class ViewCosts;
}

namespace sensable::bench {

struct HeadCameraWalkOptions {
  int width = 640, height = 480;  // the head camera's frames (the view task's field of view)
  double fps = 30;                 // the tracker's rate; the servo runs at its own period (100 Hz)
  double noise = 2;                // Gaussian, grey levels
  double sway = 0.03;              // metres the torso leans over the stance foot, mid-step
  double landing_sd = 0.01;        // metres off the planned landing, per axis, each step
  double landing_yaw_sd = 1.0;     // degrees
  // A frame is lost when the tracker reports the target lost, or its estimate of the
  // aim point is this far from the truth: confidently wrong is lost too.
  double lost_error = 0.05;
  // A frame's pose arrives this long after its capture (HRP-2: about 200 ms). The
  // walker does not know it: it finds it from the sway once `delay_window` seconds
  // have passed (at most `max_delay`), and localises by dead reckoning until then.
  double vision_delay = 0.2, delay_window = 6.0, max_delay = 0.5;
  double min_confidence = 0.45;  // eq. 6.10: below it a pose is not used to localise
  unsigned seed = 1;
};

struct HeadCameraFrame {
  double time = 0;
  double confidence = 0;
  int nodes = 0;                   // control nodes the fit used
  bool lost = false;
  bool climbing = false;           // a foot has landed above the start's ground (on the stairs)
  double aim_error = 0;            // metres: the tracked aim point against the truth
  double occlusion = 0;            // the occlusion term's cost at the true torso (10: hidden)
  double head_yaw = 0, head_pitch = 0;  // radians, the servo's
  maps::Pose2 true_foot, estimated_foot;  // the stance foot, world frame
};

struct HeadCameraWalk {
  std::vector<HeadCameraFrame> frames;
  int lost_frames = 0;
  // Those before the first foot lands higher than the start: once the robot climbs,
  // HRP-2 cannot look down far enough to keep the stairs (thesis §8.4.2).
  int lost_before_climb = 0;
  double mean_confidence = 0;
  double final_foot_error = 0;     // metres: the last landed foot, estimated against true
  double estimated_delay = -1;     // seconds, from the sway (-1: never found)
  int steps = 0;
  std::pair<planners::Foothold, planners::Foothold> final_feet;  // where the last two steps truly landed
};

// The next step for the robot to take, step k, given where it believes it stands (the
// stance from its localisation); nullopt ends the walk. Its foothold is where the robot
// means to put the foot in that belief: the walker takes it relative to the stance foot.
using StepSource = std::function<std::optional<planners::PlannedStep>(std::size_t k, const planners::Stance& believed)>;

// `view` names the target and the camera. A plan from `start`, each step taken as
// planned relative to the foot it pushes off (no replanning):
HeadCameraWalk walkWithHeadCamera(gpu::Context& context, const render::Scene& scene, const planners::ViewCosts& view,
                                  const planners::Stance& start, const std::vector<planners::PlannedStep>& steps,
                                  const HeadCameraWalkOptions& options = {});
// Or the steps as `next_step` decides them at each landing (replanning, thesis §8.7).
HeadCameraWalk walkWithHeadCamera(gpu::Context& context, const render::Scene& scene, const planners::ViewCosts& view,
                                  const planners::Stance& start, const StepSource& next_step, const HeadCameraWalkOptions& options = {});

}  // namespace sensable::bench
