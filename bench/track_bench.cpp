#include "bench/track_bench.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>

#include "bench/bench_util.h"
#include "bench/stairs_cao.h"
#include "engine/core/file_exists.h"
#include "engine/eval/pose_metrics.h"
#include "bench/visp_baseline.h"
#include "engine/core/error.h"
#include "engine/core/host_info.h"
#include "engine/geometry/pose_io.h"
#include "engine/gpu/context.h"
#include "engine/graph/frame_graph.h"
#include "engine/render/model_loaders.h"
#include "engine/render/renderer.h"
#include "engine/render/scene.h"
#include "engine/render/sequence.h"
#include "engine/render/trajectory.h"
#include "engine/track/tracker.h"
#include "engine/track/tracker_config.h"

namespace sensable::bench {
namespace {

// Thesis Table 6.1's rows. GPU rows come from a second run with per-pass timestamps,
// because on lavapipe the timestamps themselves slow the frame down; the host rows and
// the total come from the run without them.
const char* const kRetrieve = "retrieve & undistort (GPU)";
const char* const kCanny = "Canny (GPU)";
const char* const kDepth = "hidden-line depth render (GPU)";
const char* const kProject = "project x2: control nodes";
const char* const kSearch = "search x2 (GPU)";
const char* const kFit = "fit x2: Jacobians, IRLS";
const char* const kFilter = "EKF: predict, update";
const char* const kRows[] = {kRetrieve, kCanny, kDepth, kProject, kSearch, kFit, kFilter};

const char* gpuRowOf(const std::string& pass) {
  if (pass.rfind("upload", 0) == 0 || pass == "yuv_convert" || pass == "undistort") return kRetrieve;
  if (pass.rfind("gaussian", 0) == 0 || pass == "sobel" || pass.rfind("canny", 0) == 0) return kCanny;
  if (pass.rfind("hidden_line_depth", 0) == 0) return kDepth;
  if (pass.rfind("edge_search", 0) == 0) return kSearch;
  return nullptr;
}

struct Gray {
  std::vector<cv::Mat> frames;  // CV_8U, continuous
  std::vector<double> times;
};

struct Timed {
  std::vector<double> wall;                       // per frame after the warm-up
  std::map<std::string, std::vector<double>> rows;  // per Table 6.1 row
  std::vector<Eigen::Isometry3d> poses;           // every frame
  std::vector<double> nodes;
  int lost = 0;
  double last_confidence = 0;
  // ViSP on the same frames, when it ran beside ours.
  std::vector<double> visp_ms, visp_edges;
  std::vector<Eigen::Isometry3d> visp_poses;  // up to the frame it failed on, if it did
  std::string visp_failure;                   // empty while it tracked every frame
};

// How many threads lavapipe renders with: LP_NUM_THREADS, else one per core. ViSP's
// tracker uses one, so ratios are given with both counts.
int lavapipeThreads() {
  const char* set = std::getenv("LP_NUM_THREADS");
  return set && std::atoi(set) > 0 ? std::atoi(set) : int(hostInfo().threads);
}

// Our median time over the frames ViSP tracked too, over its median: the ratio.
double ratioToVisp(const Timed& t) {
  const std::vector<double> both(t.wall.begin(), t.wall.begin() + std::ptrdiff_t(std::min(t.wall.size(), t.visp_ms.size())));
  return median(both) / median(t.visp_ms);
}

// What to print after ViSP's figures when it gave up part way.
std::string vispFailureNote(const Timed& t, std::size_t frames) {
  if (t.visp_failure.empty()) return "";
  return "  ViSP gave up at frame " + std::to_string(t.visp_poses.size()) + " of " + std::to_string(frames) + " (" + t.visp_failure +
         "); its figures cover the frames before\n";
}

// Tracks every frame; `warmup` first frames are tracked but not timed. With `visp`,
// ViSP tracks each frame right after or before ours (alternately), so that the noise
// of a shared machine falls on both alike. When ViSP throws (it has lost the object),
// it is left out of the remaining frames.
Timed runOurs(gpu::Context& context, const track::TrackerConfig& config, const track::TrackedObject& object, const Gray& in,
              int warmup, VispTracker* visp = nullptr) {
  track::Tracker tracker(context, config, {object});
  Timed out;
  for (std::size_t i = 0; i < in.frames.size(); ++i) {
    const bool timed = int(i) >= warmup;
    auto run_visp = [&] {
      if (!visp) return;
      double ms = 0;
      try {
        ms = visp->track(in.frames[i].data);
      } catch (const std::runtime_error& e) {
        out.visp_failure = e.what();
        visp = nullptr;
        return;
      }
      out.visp_poses.push_back(visp->pose());
      if (timed && i > 0) out.visp_ms.push_back(ms), out.visp_edges.push_back(visp->movingEdges());
    };
    if (i % 2 == 1) run_visp();
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = tracker.track({in.frames[i].data, in.frames[i].total()}, in.times[i]);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (i % 2 == 0) run_visp();
    out.poses.push_back(r[0].cam_T_obj);
    out.lost += r[0].state == track::TrackState::Lost;
    out.last_confidence = r[0].confidence;
    if (!timed) continue;
    out.wall.push_back(ms);
    out.nodes.push_back(double(tracker.lastNodes().size()));
    std::map<std::string, double> frame;
    for (const auto& p : tracker.timings().passes)
      if (const char* row = gpuRowOf(p.name)) frame[row] += p.gpu_ms;
    const track::StageTimings& st = tracker.stageTimings();
    frame[kProject] = st.project;
    frame[kFit] = st.fit;
    frame[kFilter] = st.predict + st.filter;
    for (const auto& [row, v] : frame) out.rows[row].push_back(v);
  }
  return out;
}

// ViSP for a case, or null with the reason in `skipped`.
std::unique_ptr<VispTracker> makeVisp(const std::string& model, const geometry::CameraModel& camera, const Eigen::Isometry3d& start,
                                      const VispSettings& settings, std::string& skipped) {
  try {
    return std::make_unique<VispTracker>(model, camera, start, settings);
  } catch (const std::runtime_error& e) {
    skipped = e.what();
    return nullptr;
  }
}

// The Table 6.1 breakdown: host rows and the total from `plain`, GPU rows from `profiled`.
nlohmann::json printBreakdown(const Timed& plain, const Timed& profiled) {
  nlohmann::json rows;
  std::printf("  %-36s %10s\n", "subtask", "median ms");
  for (const char* row : kRows) {
    const Timed& source = row == kRetrieve || row == kCanny || row == kDepth || row == kSearch ? profiled : plain;
    if (!source.rows.count(row)) {
      std::printf("  %-36s %10s  (no such pass: %s)\n", row, "-",
                  row == kDepth ? "the hidden-line test casts rays at the triangles, in the search"
                                : "gray frames without lens distortion");
      continue;
    }
    const double v = median(source.rows.at(row));
    std::printf("  %-36s %10.3f\n", row, v);
    rows[row] = v;
  }
  std::printf("  %-36s %10.3f  (wall clock without timestamps; rows are medians and leave out\n"
              "  %-36s %10s   submission and waits, so they need not add up)\n",
              "total per frame", median(plain.wall), "", "");
  return rows;
}

// Mean translation error as a fraction of the distance, and mean rotation error.
std::pair<double, double> errorAgainst(const std::vector<Eigen::Isometry3d>& poses, const std::vector<Eigen::Isometry3d>& truth) {
  double t = 0, r = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    t += (poses[i].translation() - truth[i].translation()).norm() / truth[i].translation().norm();
    r += eval::rotationErrorDeg(poses[i], truth[i]);
  }
  return {t / double(poses.size()), r / double(poses.size())};
}

nlohmann::json benchStairs(gpu::Context& context, const TrackBenchOptions& o, int w, int h) {
  const std::string scene_path = std::string(SENSABLE_SCENES_DIR) + "/stairs_white.json";
  const render::Scene scene = render::loadScene(scene_path);
  const auto& obj = scene.objects[std::size_t(scene.findObject("stairs"))];
  const geometry::CameraModel camera{w, h, 0.94 * w, 0.94 * w, (w - 1) / 2.0, (h - 1) / 2.0, {}};
  render::Renderer renderer(context, {w, h, render::kRenderColour});
  std::vector<render::Instance> instances;
  for (const auto& so : scene.objects) instances.push_back({renderer.addModel(scene.models[std::size_t(so.model)]), so.world_T_object, so.id});
  render::TrajectoryOptions traj;
  traj.target = render::sceneTarget(scene);
  const auto samples = render::makeTrajectory(traj);
  Gray in;
  std::vector<Eigen::Isometry3d> truth;
  for (int i = 0; i < o.frames; ++i) {
    const auto& s = samples[std::size_t(i) % samples.size()];
    const auto r = renderer.render(render::PerspectiveView{camera, s.world_T_cam.inverse(), 0.05, 50}, instances);
    cv::Mat gray;
    cv::cvtColor(cv::Mat(h, w, CV_8UC4, const_cast<std::uint8_t*>(r.rgba.data())), gray, cv::COLOR_RGBA2GRAY);
    in.frames.push_back(gray);
    in.times.push_back(s.time);
    truth.push_back(s.world_T_cam.inverse() * obj.world_T_object);
  }
  const track::TrackedObject tracked{"stairs", scene.models[std::size_t(obj.model)], truth[0]};
  track::TrackerConfig config = o.tracker_config.empty() ? track::TrackerConfig{} : track::loadTrackerConfig(o.tracker_config);
  config.camera = camera;
  // A node spacing that gives about the wanted number of nodes on the first frame.
  {
    track::Tracker probe(context, config, {tracked});
    probe.track({in.frames[0].data, in.frames[0].total()}, 0);
    config.nodes.spacing *= std::max(0.2, double(probe.lastNodes().size()) / double(o.target_nodes));
  }
  // ViSP on the same frames, model and initial pose, sampling edges as densely as our
  // nodes and searching as far as our cutoff.
  VispSettings settings;
  settings.sample_step = std::max(1, int(std::lround(config.nodes.spacing)));
  settings.range = config.search.cutoff;
  const std::string cao = writeStairsCao(scene_path, o.json_path);
  std::string skipped;
  const std::unique_ptr<VispTracker> visp = makeVisp(cao, camera, truth[0], settings, skipped);
  const Timed plain = runOurs(context, config, tracked, in, 3, visp.get());
  std::filesystem::remove(cao);
  // The same with the hidden-line test on a depth render, as for models over
  // nodes.raycast_triangles triangles.
  track::TrackerConfig with_render = config;
  with_render.nodes.raycast_triangles = 0;
  const Timed rendered = runOurs(context, with_render, tracked, in, 3);
  config.gpu_timestamps = true;
  const Timed profiled = runOurs(context, config, tracked, in, 3);
  const auto [t_err, r_err] = errorAgainst(plain.poses, truth);
  std::printf("== white stairs, semicircle, %dx%d: %.0f control nodes (spacing %.1f px), %d frames, %d lost ==\n", w, h,
              median(plain.nodes), config.nodes.spacing, o.frames, plain.lost);
  nlohmann::json c;
  c["sequence"] = "stairs_white semicircle";
  c["width"] = w;
  c["height"] = h;
  c["nodes"] = median(plain.nodes);
  c["lost_frames"] = plain.lost;
  c["subtask_ms"] = printBreakdown(plain, profiled);
  c["total_ms"] = median(plain.wall);
  c["mean_translation_error_percent"] = 100 * t_err;
  c["mean_rotation_error_deg"] = r_err;
  std::printf("  accuracy: mean error %.3f %% of the distance, %.3f deg\n", 100 * t_err, r_err);
  const auto [rt_err, rr_err] = errorAgainst(rendered.poses, truth);
  std::printf("  with the hidden-line test on a depth render instead of rays (%zu triangles): %.3f ms per frame, %d lost,\n"
              "  mean error %.3f %% of the distance, %.3f deg\n",
              tracked.model.triangleCount(), median(rendered.wall), rendered.lost, 100 * rt_err, rr_err);
  c["triangles"] = tracked.model.triangleCount();
  c["depth_render_hidden_line"] = {{"total_ms", median(rendered.wall)}, {"lost_frames", rendered.lost},
                                   {"mean_translation_error_percent", 100 * rt_err}, {"mean_rotation_error_deg", rr_err}};
  if (visp) {
    const auto [vt, vr] = errorAgainst(plain.visp_poses, truth);
    const double ratio = ratioToVisp(plain);
    std::printf("  ViSP %s (edge, sample step %d px, range %d px, %.0f moving edges), frames alternating with ours:\n"
                "  %.3f ms per frame, ours (lavapipe threads: %d) / ViSP (1 thread) %.2fx; its accuracy: mean error %.3f %% of the"
                " distance, %.3f deg\n",
                VispTracker::version().c_str(), settings.sample_step, settings.range, median(plain.visp_edges), median(plain.visp_ms),
                lavapipeThreads(), ratio, 100 * vt, vr);
    std::printf("%s", vispFailureNote(plain, in.frames.size()).c_str());
    c["visp"] = {{"median_ms", median(plain.visp_ms)}, {"threads", 1}, {"moving_edges", median(plain.visp_edges)}, {"sample_step", settings.sample_step},
                 {"range", settings.range}, {"mean_translation_error_percent", 100 * vt}, {"mean_rotation_error_deg", vr},
                 {"tracked_frames", plain.visp_poses.size()}, {"failure", plain.visp_failure}};
    c["ratio_ours_to_visp"] = ratio;
    c["lavapipe_threads"] = lavapipeThreads();
  } else {
    std::printf("  ViSP skipped: %s\n", skipped.c_str());
    c["visp"] = {{"skipped", skipped}};
  }
  std::printf("  thesis Table 6.1 (2008 GPU, 337 nodes): retrieve & undistort 5.8, Canny 0.7, project & search 12 x 2,\n"
              "  fit 0.7 x 2, Kalman filter 0.1 ms: about 32 ms\n\n");
  return c;
}

// The real ViSP cube sequence, ours beside vpMbGenericTracker (edge) from the same
// model, camera and initial pose, with the ViSP settings shipped with the sequence.
nlohmann::json benchCube(gpu::Context& context, const TrackBenchOptions& o) {
  const std::string dir = "/usr/share/visp-images-data/ViSP-images/mbt/";
  const geometry::CameraModel camera = geometry::loadCamera(dir + "cube.xml", 640, 480);
  const Eigen::Isometry3d start = geometry::loadPose(dir + "cube.0.pos");
  Gray in;
  for (int i = 0;; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "cube/image%04d.pgm", i);
    if (!fileExists(dir + name)) break;
    cv::Mat gray = cv::imread(dir + name, cv::IMREAD_GRAYSCALE);
    if (gray.empty()) throw InputError(dir + name, "image", "cannot be decoded");
    in.frames.push_back(gray);
    in.times.push_back(i / 30.0);
  }
  nlohmann::json c;
  c["sequence"] = "visp-images-data mbt/cube";
  if (in.frames.empty()) {
    std::printf("== ViSP cube: skipped, %s not found (apt install visp-images-data) ==\n\n", dir.c_str());
    c["skipped"] = "visp-images-data is not installed";
    return c;
  }
  track::TrackerConfig config = o.tracker_config.empty() ? track::TrackerConfig{} : track::loadTrackerConfig(o.tracker_config);
  config.camera = camera;
  const track::TrackedObject cube{"cube", render::loadModel(dir + "cube.cao"), start};
  VispSettings settings;
  settings.config_xml = dir + "cube.xml";
  std::string skipped;
  const std::unique_ptr<VispTracker> visp = makeVisp(dir + "cube.cao", camera, start, settings, skipped);
  const Timed ours = runOurs(context, config, cube, in, 1, visp.get());
  const int threads = lavapipeThreads();
  std::printf("== real ViSP cube, 640x480, %zu frames: ours (lavapipe threads: %d) beside ViSP %s vpMbGenericTracker (edge, 1 thread),"
              " frames alternating ==\n",
              in.frames.size(), threads, VispTracker::version().c_str());
  std::printf("  %-36s %10s %10s\n", "", "ours", "ViSP");
  c["width"] = camera.width;
  c["height"] = camera.height;
  c["frames"] = in.frames.size();
  c["ours"] = {{"median_ms", median(ours.wall)}, {"lost_frames", ours.lost}, {"nodes", median(ours.nodes)}, {"lavapipe_threads", threads}};
  if (!visp) {
    std::printf("  %-36s %10.3f %10s\n  ViSP skipped: %s\n\n", "median ms per frame", median(ours.wall), "-", skipped.c_str());
    c["visp"] = {{"skipped", skipped}};
    return c;
  }
  std::vector<double> dt, dr;
  for (std::size_t i = 0; i < ours.visp_poses.size(); ++i) {
    dt.push_back(1000 * (ours.poses[i].translation() - ours.visp_poses[i].translation()).norm());
    dr.push_back(eval::rotationErrorDeg(ours.poses[i], ours.visp_poses[i]));
  }
  const double ratio = ratioToVisp(ours);
  std::printf("  %-36s %10.3f %10.3f   ours / ViSP %.2fx\n", "median ms per frame", median(ours.wall), median(ours.visp_ms), ratio);
  std::printf("  %-36s %10.0f %10.0f\n", "control nodes (ViSP: moving edges)", median(ours.nodes), median(ours.visp_edges));
  std::printf("%s", vispFailureNote(ours, in.frames.size()).c_str());
  // Where the two part for good (more than 1 cm or 3 deg apart from then on), one of
  // them has lost the cube; the overlays tell which.
  std::size_t agree_until = dt.size();
  while (agree_until > 0 && (dt[agree_until - 1] > 10 || dr[agree_until - 1] > 3)) --agree_until;
  std::printf("  agreement with ViSP: translation median %.2f mm, max %.2f mm; rotation median %.2f deg, max %.2f deg\n",
              median(dt), *std::max_element(dt.begin(), dt.end()), median(dr), *std::max_element(dr.begin(), dr.end()));
  if (agree_until < dt.size())
    std::printf("  the two part from frame %zu on (over 1 cm or 3 deg apart to the end); ours ends with confidence %.2f\n",
                agree_until, ours.last_confidence);
  std::printf("\n");
  c["visp"] = {{"version", VispTracker::version()}, {"threads", 1}, {"median_ms", median(ours.visp_ms)}, {"moving_edges", median(ours.visp_edges)},
               {"config", settings.config_xml}, {"tracked_frames", ours.visp_poses.size()}, {"failure", ours.visp_failure}};
  c["ratio_ours_to_visp"] = ratio;
  c["agreement"] = {{"translation_mm_median", median(dt)}, {"translation_mm_max", *std::max_element(dt.begin(), dt.end())},
                    {"rotation_deg_median", median(dr)}, {"rotation_deg_max", *std::max_element(dr.begin(), dr.end())},
                    {"parted_from_frame", agree_until < dt.size() ? nlohmann::json(agree_until) : nlohmann::json()}};
  return c;
}

}  // namespace

// Per frame against control nodes (ours) and moving edges (ViSP), one stairs run
// per aimed-for count: where the time goes, a fixed cost or per-node work.
nlohmann::json benchSweep(gpu::Context& context, const TrackBenchOptions& o) {
  const auto [w, h] = o.sizes.front();
  std::vector<double> nodes, ours, edges, visp;
  nlohmann::json points = nlohmann::json::array();
  for (const int target : o.sweep) {
    TrackBenchOptions one = o;
    one.target_nodes = target;
    const nlohmann::json c = benchStairs(context, one, w, h);
    nodes.push_back(c["nodes"]), ours.push_back(c["total_ms"]);
    nlohmann::json point = {{"nodes", c["nodes"]}, {"ours_ms", c["total_ms"]}};
    if (c["visp"].contains("median_ms")) {
      edges.push_back(c["visp"]["moving_edges"]), visp.push_back(c["visp"]["median_ms"]);
      point["visp_moving_edges"] = c["visp"]["moving_edges"], point["visp_ms"] = c["visp"]["median_ms"];
    }
    points.push_back(point);
  }
  std::printf("== sweep, white stairs %dx%d (ours: lavapipe threads %d; ViSP: 1 thread) ==\n", w, h, lavapipeThreads());
  std::printf("  %8s %10s %14s %10s %8s\n", "nodes", "ours ms", "ViSP edges", "ViSP ms", "ratio");
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (i < visp.size())
      std::printf("  %8.0f %10.3f %14.0f %10.3f %7.2fx\n", nodes[i], ours[i], edges[i], visp[i], ours[i] / visp[i]);
    else
      std::printf("  %8.0f %10.3f %14s %10s %8s\n", nodes[i], ours[i], "-", "-", "-");
  }
  const LineFit a = fitLine(nodes, ours), b = fitLine(edges, visp);
  std::printf("  fit, ours: %.3f ms fixed + %.4f ms per 100 nodes\n", a.intercept, 100 * a.slope);
  if (visp.size() >= 2) std::printf("  fit, ViSP: %.3f ms fixed + %.4f ms per 100 moving edges\n", b.intercept, 100 * b.slope);
  nlohmann::json out = {{"width", w}, {"height", h}, {"points", points}, {"lavapipe_threads", lavapipeThreads()},
                        {"ours", {{"fixed_ms", a.intercept}, {"per_node_ms", a.slope}}}};
  if (visp.size() >= 2) out["visp"] = {{"fixed_ms", b.intercept}, {"per_edge_ms", b.slope}, {"threads", 1}};
  return out;
}

int runTrackBench(const TrackBenchOptions& o) {
  if (o.frames < 5) throw InputError("bench track", "--frames", "must be at least 5");
  gpu::ContextOptions context_options;
  context_options.device = o.device;
  gpu::Context context(context_options);
  nlohmann::json json;
  json["machine"] = machineJson(context.deviceInfo().name, context.deviceInfo().driver);
  std::printf("%s\n2 outer iterations\n\n", machineLine(context.deviceInfo().name, context.deviceInfo().driver).c_str());
  if (!o.sweep.empty()) {
    if (o.sweep.size() < 2) throw InputError("bench track", "--sweep", "needs at least two node counts");
    json["sweep"] = benchSweep(context, o);
    writeJson(json, o.json_path);
    return 0;
  }
  for (const auto& [w, h] : o.sizes) json["cases"].push_back(benchStairs(context, o, w, h));
  if (o.visp_cube) {
    json["cases"].push_back(benchCube(context, o));
    if (lavapipeThreads() > 1) {
      // ViSP's tracker runs on one core: the same with lavapipe held to one too. It
      // reads LP_NUM_THREADS when a device is made, so a second context takes it.
      const char* before = std::getenv("LP_NUM_THREADS");
      const std::string restore = before ? before : "";
      setenv("LP_NUM_THREADS", "1", 1);
      {
        gpu::Context one_core(context_options);
        json["cases"].push_back(benchCube(one_core, o));
      }
      if (before) setenv("LP_NUM_THREADS", restore.c_str(), 1);
      else unsetenv("LP_NUM_THREADS");
    }
  }
  writeJson(json, o.json_path);
  return 0;
}

}  // namespace sensable::bench
