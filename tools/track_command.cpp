#include "tools/cli_errors.h"
#include "tools/cli_options.h"
#include "tools/track_command.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/core/file_exists.h"
#include "engine/core/error.h"
#include "engine/gpu/context.h"
#include "engine/track/tracker_config.h"
#include "tools/frame_source.h"
#include "tools/run_tracker.h"
#include "tools/tracking_inputs.h"

namespace sensable::tools {
namespace {

namespace fs = std::filesystem;

void drawOverlay(cv::Mat& bgr, const track::Tracker& tracker, const std::vector<track::ObjectResult>& results) {
  const auto& nodes = tracker.lastNodes();
  const auto& weights = tracker.lastWeights();
  // The visible parts of the model edges: consecutive nodes of one edge, joined.
  for (std::size_t i = 1; i < nodes.size(); ++i)
    if (nodes[i].object == nodes[i - 1].object && nodes[i].edge == nodes[i - 1].edge)
      cv::line(bgr, cv::Point2d(nodes[i - 1].pixel.x(), nodes[i - 1].pixel.y()), cv::Point2d(nodes[i].pixel.x(), nodes[i].pixel.y()),
               cv::Scalar(255, 160, 0), 1, cv::LINE_AA);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const double w = i < weights.size() ? weights[i] : 0;
    const cv::Point2d p(nodes[i].pixel.x(), nodes[i].pixel.y());
    cv::circle(bgr, p, 2, cv::Scalar(0, 255 * w, 255 * (1 - w)), cv::FILLED, cv::LINE_AA);  // green inlier, red outlier
  }
  for (std::size_t o = 0; o < results.size(); ++o) {  // confidence bars, top left
    const int y = 8 + int(o) * 14, width = int(std::lround(150 * results[o].confidence));
    const cv::Scalar colour = results[o].state == track::TrackState::Tracking ? cv::Scalar(0, 200, 0)
                              : results[o].state == track::TrackState::Degraded ? cv::Scalar(0, 200, 255)
                                                                                 : cv::Scalar(0, 0, 255);
    cv::rectangle(bgr, cv::Rect(8, y, 150, 10), cv::Scalar(60, 60, 60), cv::FILLED);
    cv::rectangle(bgr, cv::Rect(8, y, std::max(width, 1), 10), colour, cv::FILLED);
  }
}

}  // namespace

void addTrackOptions(CLI::App& app, TrackCommandOptions& o) {
  app.add_option("--model", o.models, "model file (.cao, .wrl, .gltf, .glb); repeat for several objects")->required();
  app.add_option("--init-pose,--init", o.init_poses, "initial cam_T_obj per model: 4x4 row-major, ViSP .pos, or auto (found in the frames)")
      ->required();
  app.add_option("--init-model", o.init_models, "textured model per --model for automatic initialisation ('-': the model itself)");
  app.add_flag("--reacquire", o.reacquire, "search again, by automatic initialisation, for objects lost --lost-frames frames");
  app.add_option("--lost-frames", o.lost_frames, "lost frames before the search starts")->capture_default_str()->check(atLeast(1));
  addViewOptions(app, o.views);
  app.add_option("--camera", o.camera, "calibration: OpenCV YAML/XML, ROS camera_info YAML or ViSP XML")->required();
  app.add_option("--images", o.images, "frames: a printf pattern (img%04d.pgm) or a glob");
  app.add_option("--video", o.video, "frames from a video file (OpenCV's decoders)");
  app.add_option("--yuv", o.yuv, "frames from a raw stream of camera frames (see --yuv-format, --size)");
  app.add_option("--yuv-format", o.yuv_format, "the raw stream's pixel format: uyvy, yuyv, uyyvyy, i420, nv12, gray8, rgb8, bgr8")->check(oneOf({"uyvy", "yuyv", "uyyvyy", "i420", "nv12", "gray8", "rgb8", "bgr8"}));
  app.add_option("--size", o.size, "the raw stream's frame size, WIDTHxHEIGHT")->check(frameSize());
  app.add_option("--first", o.first, "first index of a printf pattern")->capture_default_str()->check(atLeast(0));
  app.add_option("--fps", o.fps, "frame rate, when there is no --timestamps file")->capture_default_str()->check(inRange(0.1, 1000));
  app.add_option("--timestamps", o.timestamps, "one time in seconds per frame, increasing");
  app.add_option("--poses-out", o.poses_out, "one line per frame: [object] frame tx ty tz qx qy qz qw confidence");
  app.add_option("--overlay", o.overlay_dir, "directory for frames with nodes (by IRLS weight) and confidence bars");
  app.add_option("--report", o.report, "JSON summary");
  addDeviceOption(app, o.device);
  app.add_option("--config", o.config, "tracker settings (YAML, see tools/tracker_defaults.yaml)");
  app.add_option("--node-spacing", o.node_spacing, "pixels between control nodes (overrides --config)")->check(inRange(1, 1000));
  app.add_option("--cutoff", o.cutoff, "edge search pixels each way (overrides --config)")->check(inRange(1, 100));
  app.add_option("--hypotheses", o.hypotheses, "edges kept per node, 1-4 (overrides --config)")->check(inRange(1, 4));
  app.add_option("--outer-iterations", o.outer_iterations, "fitting rounds per frame (overrides --config)")->check(inRange(1, 100));
  app.add_option("--process-noise", o.process_noise, "filter sigma_p^2 per second (overrides --config)")->check(atLeast(0));
  app.add_flag("--moving-camera", o.moving_camera, "filter for a moving camera among static objects");
}

int runTrack(const TrackCommandOptions& o) {
  if (o.models.size() != o.init_poses.size())
    throw InputError("--init-pose", std::to_string(o.init_poses.size()) + " given", "need one per --model (" + std::to_string(o.models.size()) + ")");
  if (!(o.fps > 0)) throw InputError("--fps", std::to_string(o.fps), "must be positive");
  if (int(!o.images.empty()) + int(!o.video.empty()) + int(!o.yuv.empty()) != 1)
    throw InputError("frames", "--images/--video/--yuv", "give exactly one frame source");
  SequenceSource sequence;
  sequence.camera = o.camera, sequence.timestamps = o.timestamps, sequence.fps = o.fps;
  sequence.models = o.models, sequence.init_poses = o.init_poses;
  if (!o.images.empty()) {
    sequence.path = o.images, sequence.first = o.first;
  } else if (!o.video.empty()) {
    sequence.kind = SequenceSource::Kind::Video, sequence.path = o.video;
  } else {
    char x = 0;
    if (std::sscanf(o.size.c_str(), "%d%c%d", &sequence.width, &x, &sequence.height) != 3 || x != 'x' || sequence.width <= 0 ||
        sequence.height <= 0)
      throw InputError("--size", o.size, "expected WIDTHxHEIGHT for the raw stream");
    if (o.yuv_format.empty()) throw InputError("--yuv-format", "", "is needed with --yuv");
    sequence.kind = SequenceSource::Kind::Raw, sequence.path = o.yuv;
    sequence.format = image::parsePixelFormat(o.yuv_format, "--yuv-format");
  }
  track::TrackerConfig config;
  if (!o.config.empty()) config = track::loadTrackerConfig(o.config);
  if (o.node_spacing) config.nodes.spacing = *o.node_spacing;
  if (o.cutoff) config.search.cutoff = *o.cutoff;
  if (o.hypotheses) config.search.hypotheses = *o.hypotheses;
  if (o.outer_iterations) config.outer_iterations = *o.outer_iterations;
  if (o.process_noise) config.filter.process_noise = *o.process_noise;
  if (o.moving_camera) config.filter.frame = track::MotionFrame::Camera;
  TrackingInputs inputs = openTrackingInputs(sequence, config);
  FrameSource* source = inputs.frames.get();
  if (!o.overlay_dir.empty() && fileExists(o.overlay_dir))
    throw InputError(o.overlay_dir, "--overlay", "exists already; remove it or choose another");
  gpu::ContextOptions context_options;
  context_options.device = o.device;
  gpu::Context context(context_options);
  RunTracker run(context, inputs, {o.init_models, o.views, o.reacquire, o.lost_frames});
  track::Tracker& tracker = run.tracker();
  std::vector<TrackingEvent> events;

  const std::string poses_partial = o.poses_out + ".partial", overlay_partial = o.overlay_dir + ".partial";
  std::ofstream poses;
  if (!o.poses_out.empty()) {
    poses.open(poses_partial);
    if (!poses) throw InputError(o.poses_out, "--poses-out", "cannot be written");
  }
  if (!o.overlay_dir.empty()) fs::create_directories(overlay_partial);
  std::vector<double> ms;
  std::vector<int> lost(o.models.size(), 0);
  std::vector<double> confidence(o.models.size(), 0);
  std::size_t frame_count = 0;
  try {
    std::vector<std::uint8_t> frame;
    for (std::size_t f = 0; source->next(frame); ++f) {
      frame_count = f + 1;
      const double time = inputs.timeOf(f);
      const auto t0 = std::chrono::steady_clock::now();
      const std::size_t seen = events.size();
      const std::vector<track::ObjectResult> results = run.track(frame, time, f, events);
      for (std::size_t e = seen; e < events.size(); ++e) std::printf("%s\n", events[e].describe(o.models[events[e].object]).c_str());
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      for (std::size_t k = 0; k < results.size(); ++k) {
        lost[k] += results[k].state == track::TrackState::Lost;
        confidence[k] += results[k].confidence;
        if (poses) {
          const Eigen::Quaterniond q(results[k].cam_T_obj.linear());
          const Eigen::Vector3d t = results[k].cam_T_obj.translation();
          if (results.size() > 1) poses << k << ' ';
          char line[256];
          std::snprintf(line, sizeof line, "%zu %.6f %.6f %.6f %.7f %.7f %.7f %.7f %.4f\n", f, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(),
                        q.w(), results[k].confidence);
          poses << line;
        }
      }
      if (!o.overlay_dir.empty()) {
        std::vector<std::uint8_t> gray = FrameSource::grayOf(frame, source->format(), source->width(), source->height());
        cv::Mat bgr;
        cv::cvtColor(cv::Mat(source->height(), source->width(), CV_8U, gray.data()), bgr, cv::COLOR_GRAY2BGR);
        drawOverlay(bgr, tracker, results);
        char name[32];
        std::snprintf(name, sizeof name, "%06zu.png", f);
        if (!cv::imwrite((fs::path(overlay_partial) / name).string(), bgr)) throw Error("cannot write the overlay frames");
      }
    }
    if (frame_count == 0) throw InputError(source->where(), "frames", "the sequence is empty");
  } catch (...) {
    std::error_code ignored;
    if (poses.is_open()) poses.close();
    fs::remove(poses_partial, ignored);
    fs::remove_all(overlay_partial, ignored);
    throw;
  }
  if (poses.is_open()) {
    poses.close();
    fs::rename(poses_partial, o.poses_out);
  }
  if (!o.overlay_dir.empty()) fs::rename(overlay_partial, o.overlay_dir);
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  const double median_ms = sorted[sorted.size() / 2];
  std::printf("tracked %zu frames, median %.2f ms per frame\n", frame_count, median_ms);
  nlohmann::json report;
  report["frames"] = frame_count;
  report["median_ms_per_frame"] = median_ms;
  if (run.acquiring()) report["acquisition_events"] = eventsJson(events);
  for (std::size_t k = 0; k < o.models.size(); ++k) {
    std::printf("  %s: %d frames lost, mean confidence %.3f\n", o.models[k].c_str(), lost[k], confidence[k] / double(frame_count));
    nlohmann::json object = {{"model", o.models[k]}, {"lost_frames", lost[k]}, {"mean_confidence", confidence[k] / double(frame_count)}};
    if (run.searching(k) && !run.lastFailure(k).empty()) {  // still not found at the end: say why
      std::printf("    not found at the end; last attempt: %s\n", run.lastFailure(k).c_str());
      object["last_init_failure"] = run.lastFailure(k);
    }
    report["objects"].push_back(object);
  }
  if (!o.report.empty()) {
    std::ofstream out(o.report);
    if (!out) throw InputError(o.report, "--report", "cannot be written");
    out << report.dump(2) << "\n";
  }
  return 0;
}

}  // namespace sensable::tools
