#include "tools/cli_errors.h"
#include "tools/cli_options.h"
#include "tools/render_sequence.h"

#include <cstdio>

#include "engine/core/error.h"
#include "engine/gpu/context.h"
#include "engine/render/scene.h"
#include "engine/render/sequence.h"

namespace sensable::tools {

void addRenderSequenceOptions(CLI::App& app, RenderSequenceOptions& o) {
  app.add_option("scene", o.scene, "scene file (JSON, see scenes/)")->required();
  app.add_option("trajectory", o.trajectory, "semicircle, tripod, walking, handheld or keyframes:FILE")->required();
  app.add_option("-o,--output", o.output, "output directory (must not exist)")->required();
  app.add_option("--calibration", o.calibration, "camera calibration (OpenCV YAML/XML); overrides the options below");
  app.add_option("--width", o.width, "image width")->capture_default_str()->check(inRange(1, 16384));
  app.add_option("--height", o.height, "image height")->capture_default_str()->check(inRange(1, 16384));
  app.add_option("--fx", o.fx, "focal length x (pixels)")->capture_default_str()->check(positive());
  app.add_option("--fy", o.fy, "focal length y (pixels)")->capture_default_str()->check(positive());
  app.add_option("--cx", o.cx, "principal point x (default: image centre)")->check(atLeast(-1e6));
  app.add_option("--cy", o.cy, "principal point y (default: image centre)")->check(atLeast(-1e6));
  app.add_option("--distortion", o.distortion, "k1,k2,p1,p2[,k3[,k4,k5,k6]] applied in the image")->delimiter(',');
  app.add_option("--fps", o.fps, "frames per second")->capture_default_str()->check(inRange(0.1, 1000));
  app.add_option("--duration", o.duration, "seconds (0: the trajectory's own)")->capture_default_str()->check(atLeast(0));
  app.add_option("--format", o.format, "png, uyvy (YUV 4:2:2) or uyyvyy (IIDC 4:1:1)")->capture_default_str()->check(oneOf({"png", "uyvy", "uyyvyy"}));
  app.add_option("--noise", o.noise, "Gaussian image noise sigma, gray levels")->capture_default_str()->check(inRange(0, 255));
  app.add_option("--motion-blur", o.motion_blur, "exposure as a fraction of the frame interval")->capture_default_str()->check(inRange(0, 1));
  app.add_option("--exposure", o.exposure, "relative exposure change amplitude (over 5 s)")->capture_default_str()->check(inRange(0, 1));
  app.add_flag("--occluder", o.occluder, "a pole passing between camera and target");
  app.add_flag("--overlay", o.overlay, "draw the ground-truth model edges onto the frames");
  app.add_option("--seed", o.seed, "random seed (trajectory jitter, noise)")->capture_default_str()->check(atLeast(0));
  addDeviceOption(app, o.device);
}

int runRenderSequence(const RenderSequenceOptions& o) {
  const render::Scene scene = render::loadScene(o.scene);
  render::SequenceOptions options;
  if (!o.calibration.empty()) {
    options.camera = geometry::loadCamera(o.calibration);
  } else {
    options.camera = {o.width, o.height, o.fx, o.fy, o.cx < 0 ? (o.width - 1) / 2.0 : o.cx,
                      o.cy < 0 ? (o.height - 1) / 2.0 : o.cy, o.distortion};
    options.camera.validate("--width/--height/--fx/--fy/--cx/--cy/--distortion");
  }
  options.format = o.format;
  options.noise_sigma = o.noise;
  options.motion_blur = o.motion_blur;
  options.exposure_change = o.exposure;
  options.occluder = o.occluder;
  options.overlay = o.overlay;
  options.seed = o.seed;
  render::TrajectoryOptions trajectory;
  trajectory.type = o.trajectory;
  trajectory.fps = o.fps;
  trajectory.duration = o.duration;
  trajectory.target = render::sceneTarget(scene);
  trajectory.seed = o.seed;
  const auto samples = render::makeTrajectory(trajectory);
  gpu::ContextOptions context_options;
  context_options.device = o.device;
  gpu::Context context(context_options);
  const render::SequenceReport report = render::writeSequence(context, scene, samples, options, o.output);
  std::printf("wrote %d frames to %s (%.1f ms per frame)\n", report.frames, o.output.c_str(), report.seconds_per_frame * 1000);
  return 0;
}

}  // namespace sensable::tools
