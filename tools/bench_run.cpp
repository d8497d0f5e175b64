#include "tools/bench_run.h"

#include <nlohmann/json.hpp>
#include <fcntl.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "bench/bench_util.h"
#include "bench/stairs_cao.h"
#include "bench/suite.h"
#include "bench/visp_baseline.h"
#include "engine/core/file_exists.h"
#include "engine/core/atomic_file.h"
#include "engine/core/cache_dir.h"
#include "engine/core/error.h"
#include "engine/core/file_pattern.h"
#include "engine/eval/pose_metrics.h"
#include "engine/eval/reference_poses.h"
#include "engine/gpu/context.h"
#include "engine/graph/frame_graph.h"
#include "engine/render/scene.h"
#include "engine/render/sequence.h"
#include "engine/render/trajectory.h"
#include "engine/track/tracker.h"
#include "engine/track/tracker_config.h"
#include "tools/plots.h"
#include "tools/run_tracker.h"
#include "tools/track_command.h"
#include "tools/tracking_inputs.h"

namespace sensable::tools {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A baseline's share of a run: ViSP edge only ("baseline") or edge+KLT ("baseline_klt").
struct BaselineRun {
  std::string key;
  bool klt = false;
  std::unique_ptr<bench::VispTracker> tracker;  // null when skipped or stopped
  std::vector<double> ms;
  std::vector<eval::TrackedPose> poses;  // object 0, while it tracked
  std::string skipped;  // why it did not run, or where it stopped
};

// What one sequence's run collected, frame by frame.
struct SequenceRun {
  std::vector<double> times, ours_ms;
  std::vector<std::size_t> ours_ms_frames;  // the frame of each ours_ms (frames without GPU timestamps)
  std::vector<std::vector<eval::TrackedPose>> ours;  // per object
  std::vector<std::vector<double>> confidence, nodes, inliers;  // per object
  std::vector<BaselineRun> baselines;
  std::vector<std::vector<Eigen::Vector3d>> model_points;  // per object, for ADD and its AUC
  std::map<std::string, std::vector<double>> pass_gpu_ms, pass_cpu_ms;  // timestamped frames, summed per pass name
  std::vector<std::string> pass_order;  // the names in execution order
  std::map<std::string, std::vector<double>> stage_ms;
  std::vector<TrackingEvent> events;  // losses and finds, where the sequence initialises itself
  std::vector<std::string> last_init_failure;  // per object: why its latest initialisation failed, if one did
  bool acquiring = false;
  bool interrupted = false;
};

json poseJson(const Eigen::Isometry3d& p) {
  const Eigen::Quaterniond q(p.linear());
  const Eigen::Vector3d t = p.translation();
  return {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
}

json statsJson(const eval::ErrorStats& s) { return {{"mean", s.mean}, {"median", s.median}, {"rms", s.rms}, {"max", s.max}}; }

// Error statistics over `n` values; nulls when there are none (no frame had a pose).
json errorJson(const eval::ErrorStats& s, std::size_t n) {
  return n > 0 ? statsJson(s) : json{{"mean", nullptr}, {"median", nullptr}, {"rms", nullptr}, {"max", nullptr}};
}

json accuracyJson(const eval::Accuracy& a) {
  json j = {{"frames", a.frames},
            {"frames_without_pose", a.unposed},
            {"translation_mm", errorJson(a.translation, a.translation_mm.size())},
            {"rotation_deg", errorJson(a.rotation, a.rotation_deg.size())},
            {"success_5cm_5deg", a.success_5cm_5deg},
            {"success_2cm_2deg", a.success_2cm_2deg},
            {"losses", a.losses}};
  j["auc_add"] = a.auc ? json(*a.auc) : json();
  return j;
}

json timeJson(const std::vector<double>& ms) {
  const eval::ErrorStats s = eval::statsOf(ms);
  return {{"median", s.median}, {"mean", s.mean}, {"max", s.max}, {"frames", ms.size()}};
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return text;
}

// The bench's machine record (CPU, device, driver), with the host, OS and core count.
json machineJson(const gpu::Context& context) {
  utsname u{};
  uname(&u);
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  json j = bench::machineJson(context.deviceInfo().name, context.deviceInfo().driver);
  j["host"] = host;
  j["os"] = std::string(u.sysname) + " " + u.release + " " + u.machine;
  j["cpus"] = std::thread::hardware_concurrency();
  return j;
}

std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A synthetic entry as an ordinary one. It is rendered into the cache on first use,
// keyed by the scene file's text and every option, and then read from there: its
// frames and camera, the scene's tracked objects as models ("SCENE.json#OBJECT"),
// started at their true first poses unless it says init: auto, and its ground truth.
bench::SuiteSequence materialise(const bench::SuiteSequence& s, gpu::Context& context) {
  if (!s.synthetic) return s;
  const bench::SuiteSynthetic& y = *s.synthetic;
  std::ostringstream key;
  key << fileText(y.scene) << '|' << y.trajectory << '|' << y.width << 'x' << y.height << '|' << y.fps << '|' << y.duration << '|'
      << y.noise << '|' << y.motion_blur << '|' << y.exposure << '|' << y.occluder << '|' << y.seed;
  char hash[20];
  std::snprintf(hash, sizeof hash, "%016zx", std::hash<std::string>{}(key.str()));
  const fs::path dir = cacheRoot() / "sequences" / (s.name + "-" + hash);
  const render::Scene scene = render::loadScene(y.scene);
  if (!fileExists(dir / "sequence.json")) {
    fs::create_directories(dir.parent_path());
    render::SequenceOptions options;
    const double f = 0.94 * y.width;  // the focal length of bench track's stairs
    options.camera = {y.width, y.height, f, f, (y.width - 1) / 2.0, (y.height - 1) / 2.0, {}};
    options.noise_sigma = y.noise, options.motion_blur = y.motion_blur, options.exposure_change = y.exposure;
    options.occluder = y.occluder, options.seed = y.seed;
    render::TrajectoryOptions trajectory;
    trajectory.type = y.trajectory, trajectory.fps = y.fps, trajectory.duration = y.duration, trajectory.seed = y.seed;
    trajectory.target = render::sceneTarget(scene);
    const auto t0 = std::chrono::steady_clock::now();
    const render::SequenceReport report = render::writeSequence(context, scene, render::makeTrajectory(trajectory), options, dir.string());
    std::fprintf(stderr, "%s: rendered %d frames into %s in %.1f s\n", s.name.c_str(), report.frames, dir.c_str(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  bench::SuiteSequence r = s;
  r.synthetic.reset();
  const bool automatic = !s.init.empty();  // init: auto
  r.init.clear();
  r.frames.path = (dir / "frames" / "%06d.png").string();
  r.camera = (dir / "camera.yaml").string();
  r.fps = y.fps;
  for (const render::SceneObject& o : scene.objects) {
    if (!o.tracked) continue;
    eval::ReferenceSpec truth;
    truth.format = eval::PoseFormat::SequenceCsv;
    truth.path = (dir / "ground_truth.csv").string();
    truth.object_name = o.name;
    const fs::path start = dir / (o.name + ".0.pos");
    if (!fileExists(start)) {
      const Eigen::Matrix4d m = eval::loadReferencePoses(truth, {0.0})[0]->matrix();
      std::ofstream out(start);
      for (int i = 0; i < 16; ++i) out << m(i / 4, i % 4) << (i % 4 == 3 ? '\n' : ' ');
    }
    r.models.push_back(y.scene + "#" + o.name);
    r.init.push_back(automatic ? "auto" : start.string());
    r.ground_truth.push_back(truth);
  }
  if (r.models.empty()) throw InputError(y.scene, "objects", "has no tracked object");
  return r;
}

AutoInitSettings autoInitOf(const bench::SuiteSequence& s) {
  const bench::SuiteAutoInit& a = s.auto_init;
  return {a.models, {a.views, a.ratio}, a.reacquire, a.lost_frames};
}

SequenceSource sourceOf(const bench::SuiteSequence& s) {
  SequenceSource src;
  src.kind = s.frames.kind == bench::SuiteFrames::Kind::Images  ? SequenceSource::Kind::Images
             : s.frames.kind == bench::SuiteFrames::Kind::Video ? SequenceSource::Kind::Video
                                                                 : SequenceSource::Kind::Raw;
  src.path = s.frames.path, src.first = s.frames.first, src.format = s.frames.format;
  src.camera = s.camera, src.timestamps = s.timestamps, src.fps = s.fps;
  src.models = s.models, src.init_poses = s.init;
  return src;
}

// ViSP beside ours when it can take the sequence, else null with the reason.
std::unique_ptr<bench::VispTracker> baselineFor(const BenchRunOptions& o, const bench::SuiteSequence& s, const TrackingInputs& in,
                                                bool klt, std::string& skipped) {
  if (o.baseline == "none") return skipped = "not asked for (--baseline none)", nullptr;
  if (!in.objects.empty() && !in.objects[0].initial_cam_T_obj)
    return skipped = "needs a starting pose, and this sequence initialises itself", nullptr;
  std::string model = s.models.empty() ? "" : s.models[0];
  if (const auto hash = model.rfind(".json#"); hash != std::string::npos) {
    // A scene's object: ViSP reads .cao, which the stairs shape can be written as.
    try {
      model = bench::writeStairsCao(model.substr(0, hash + 5), (fs::path(o.out_dir) / s.name).string());
    } catch (const InputError& e) {
      return skipped = std::string("no ViSP model for this scene's object: ") + e.what(), nullptr;
    }
  }
  if (s.models.size() != 1) return skipped = "ViSP's baseline here tracks one object", nullptr;
  if (in.config.camera.hasDistortion()) return skipped = "the camera has lens distortion, which ViSP models differently", nullptr;
  // Our settings where ViSP has the same one: it samples moving edges as densely as
  // our node spacing and searches as far as our cutoff.
  bench::VispSettings settings;
  settings.sample_step = std::max(1, int(std::lround(in.config.nodes.spacing)));
  settings.range = in.config.search.cutoff;
  settings.klt = klt;
  try {
    return std::make_unique<bench::VispTracker>(model, in.config.camera, *in.objects[0].initial_cam_T_obj, settings);
  } catch (const std::runtime_error& e) {
    skipped = e.what();
    return nullptr;
  }
}

// Frames an image sequence holds (consecutive files from the first index), or 0.
std::size_t expectedFrames(const bench::SuiteSequence& s, int max_frames) {
  std::size_t n = 0;
  if (s.frames.kind == bench::SuiteFrames::Kind::Images)
    while ((max_frames <= 0 || n < std::size_t(max_frames)) && fileExists(patternFile(s.frames.path, s.frames.first + int(n)))) ++n;
  return n;
}

SequenceRun runSequence(const BenchRunOptions& o, gpu::Context& context, const bench::SuiteSequence& s, TrackingInputs& in,
                        const std::atomic<bool>& stop, const FrameProgress& progress, Progress where) {
  SequenceRun run;
  for (const bool klt : {false, true}) {
    BaselineRun b;
    b.key = klt ? "baseline_klt" : "baseline", b.klt = klt;
    b.tracker = baselineFor(o, s, in, klt, b.skipped);
    run.baselines.push_back(std::move(b));
  }
  const std::size_t objects = in.objects.size();
  for (const track::TrackedObject& object : in.objects) {
    std::vector<Eigen::Vector3d> points;
    for (const Eigen::Vector3f& p : object.model.trianglePositions()) points.push_back(p.cast<double>());
    run.model_points.push_back(std::move(points));
  }
  RunTracker runner(context, in, autoInitOf(s));
  track::Tracker& tracker = runner.tracker();
  run.acquiring = runner.acquiring();
  run.ours.resize(objects), run.confidence.resize(objects), run.nodes.resize(objects), run.inliers.resize(objects);
  std::vector<std::uint8_t> frame;
  const auto started = std::chrono::steady_clock::now();
  for (std::size_t f = 0; (o.max_frames <= 0 || f < std::size_t(o.max_frames)) && in.frames->next(frame); ++f) {
    if (stop) {
      run.interrupted = true;
      return run;
    }
    const double time = in.timeOf(f);
    const bool timed = o.timed_every > 0 && f % std::size_t(o.timed_every) == 0;
    tracker.setGpuTimestamps(timed);
    auto run_visp = [&] {
      for (BaselineRun& b : run.baselines) {
        if (!b.tracker) continue;
        try {
          const std::vector<std::uint8_t> gray = FrameSource::grayOf(frame, in.frames->format(), in.frames->width(), in.frames->height());
          b.ms.push_back(b.tracker->track(gray.data()));
          b.poses.push_back({b.tracker->pose(), false});
        } catch (const std::runtime_error& e) {
          b.skipped = std::string("stopped at frame ") + std::to_string(f) + ": " + e.what();
          b.tracker.reset();
        }
      }
    };
    if (f % 2 == 1) run_visp();  // alternate which goes first, so machine noise falls on both
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<track::ObjectResult> results = runner.track(frame, time, f, run.events);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (f % 2 == 0) run_visp();
    run.times.push_back(time);
    if (!timed) run.ours_ms.push_back(ms), run.ours_ms_frames.push_back(f);  // timestamps slow lavapipe down: those frames give the passes
    std::vector<int> inliers(objects, 0);
    for (std::size_t i = 0; i < tracker.lastNodes().size() && i < tracker.lastWeights().size(); ++i)
      inliers[std::size_t(tracker.lastNodes()[i].object)] += tracker.lastWeights()[i] > 0.5;
    for (std::size_t k = 0; k < objects; ++k) {
      run.ours[k].push_back({results[k].cam_T_obj, results[k].state == track::TrackState::Lost, !runner.searching(k)});
      run.confidence[k].push_back(results[k].confidence);
      run.nodes[k].push_back(results[k].nodes);
      run.inliers[k].push_back(inliers[k]);
    }
    if (timed) {
      std::map<std::string, double> gpu, cpu;
      for (const auto& p : tracker.timings().passes) gpu[p.name] += p.gpu_ms, cpu[p.name] += p.cpu_ms;
      for (const auto& p : tracker.timings().passes)
        if (std::find(run.pass_order.begin(), run.pass_order.end(), p.name) == run.pass_order.end()) run.pass_order.push_back(p.name);
      for (const auto& [name, v] : gpu) run.pass_gpu_ms[name].push_back(v), run.pass_cpu_ms[name].push_back(cpu[name]);
    }
    const track::StageTimings& st = tracker.stageTimings();
    for (const auto& [name, v] : {std::pair{"predict", st.predict}, {"project", st.project}, {"fit", st.fit}, {"graph", st.graph},
                                  {"filter", st.filter}})
      run.stage_ms[name].push_back(v);
    if (progress) {
      where.frame = f;
      where.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      progress(where);
    }
  }
  if (run.times.empty()) throw InputError(in.frames->where(), "frames", "the sequence is empty");
  for (std::size_t k = 0; k < objects; ++k) run.last_init_failure.push_back(runner.lastFailure(k));
  return run;
}

// A baseline's times, its agreement with us, and its accuracy against the ground truth.
json baselineJson(const bench::SuiteSequence& s, const SequenceRun& run, const BaselineRun& base) {
  json b;
  b["name"] = "ViSP " + bench::VispTracker::version() + " vpMbGenericTracker (" + (base.klt ? "edge+KLT" : "edge") + ")";
  if (!base.ms.empty()) {
    b["time_ms"] = timeJson(base.ms);
    b["frames"] = base.poses.size();
    // Over the frames both ran: a baseline that stopped early ran only the first ones.
    const auto both = std::lower_bound(run.ours_ms_frames.begin(), run.ours_ms_frames.end(), base.ms.size()) - run.ours_ms_frames.begin();
    const std::vector<double> ours_ms(run.ours_ms.begin(), run.ours_ms.begin() + both);
    if (!ours_ms.empty()) b["ratio_ours_to_baseline"] = bench::median(ours_ms) / bench::median(base.ms);
    else b["ratio_note"] = "no frame timed by both";
    b["ratio_frames"] = ours_ms.size();
    // Agreement: our poses against the baseline's, over the frames it tracked.
    const std::vector<eval::TrackedPose> ours(run.ours[0].begin(), run.ours[0].begin() + std::ptrdiff_t(base.poses.size()));
    std::vector<std::optional<Eigen::Isometry3d>> poses;
    for (const auto& p : base.poses) poses.emplace_back(p.cam_T_obj);
    b["agreement"] = accuracyJson(eval::compare(ours, poses));
    if (!s.ground_truth.empty()) {
      const std::vector<double> times(run.times.begin(), run.times.begin() + std::ptrdiff_t(base.poses.size()));
      eval::AccuracyOptions options;
      options.model_points = run.model_points[0];
      b["accuracy"] = accuracyJson(eval::compare(base.poses, eval::loadReferencePoses(s.ground_truth[0], times), options));
    }
  }
  if (!base.skipped.empty()) b["skipped"] = base.skipped;
  return b;
}

json sequenceJson(const bench::SuiteSequence& s, const SequenceRun& run, const TrackingInputs& in) {
  json j;
  j["name"] = s.name;
  j["frames"] = run.times.size();
  j["width"] = in.config.camera.width, j["height"] = in.config.camera.height;
  j["time_ms"] = timeJson(run.ours_ms);
  j["passes"] = json::array();
  for (const std::string& name : run.pass_order)
    j["passes"].push_back({{"name", name},
                           {"gpu_ms_median", bench::median(run.pass_gpu_ms.at(name))},
                           {"cpu_ms_median", bench::median(run.pass_cpu_ms.at(name))}});
  for (const auto& [name, v] : run.stage_ms) j["stages_ms_median"][name] = bench::median(v);
  for (std::size_t k = 0; k < run.ours.size(); ++k) {
    json o;
    o["model"] = s.models[k];
    int lost = 0;
    for (const auto& p : run.ours[k]) lost += p.lost;
    o["lost_frames"] = lost;
    o["confidence"] = statsJson(eval::statsOf(run.confidence[k]));
    o["nodes_median"] = bench::median(run.nodes[k]);
    o["inliers_median"] = bench::median(run.inliers[k]);
    if (run.acquiring && !run.last_init_failure[k].empty()) o["last_init_failure"] = run.last_init_failure[k];
    if (!s.ground_truth.empty()) {
      const auto truth = eval::loadReferencePoses(s.ground_truth[k], run.times);
      eval::AccuracyOptions options;
      options.model_points = run.model_points[k];
      const eval::Accuracy a = eval::compare(run.ours[k], truth, options);
      o["accuracy"] = accuracyJson(a);
      o["losses"] = a.losses;
    } else {
      o["accuracy"] = json();
    }
    j["objects"].push_back(o);
  }
  for (const BaselineRun& base : run.baselines) j[base.key] = baselineJson(s, run, base);
  if (run.acquiring) j["acquisition_events"] = eventsJson(run.events);
  for (std::size_t f = 0; f < run.times.size(); ++f) {
    json frame = {{"t", run.times[f]}};
    for (std::size_t k = 0; k < run.ours.size(); ++k)
      frame["objects"].push_back({{"pose", poseJson(run.ours[k][f].cam_T_obj)},
                                  {"confidence", run.confidence[k][f]},
                                  {"lost", run.ours[k][f].lost},
                                  {"posed", run.ours[k][f].posed},
                                  {"nodes", run.nodes[k][f]},
                                  {"inliers", run.inliers[k][f]}});
    for (const BaselineRun& base : run.baselines)
      if (f < base.poses.size()) frame[base.key + "_pose"] = poseJson(base.poses[f].cam_T_obj);
    j["per_frame"].push_back(frame);
  }
  return j;
}

// Per frame: the translation error (mm) of `run` against `reference`, NaN where there is none.
std::vector<double> errorSeries(const std::vector<eval::TrackedPose>& run, const std::vector<std::optional<Eigen::Isometry3d>>& reference) {
  std::vector<double> mm(run.size(), std::nan(""));
  for (std::size_t f = 0; f < run.size() && f < reference.size(); ++f)
    if (reference[f]) mm[f] = 1000 * eval::translationError(run[f].cam_T_obj, *reference[f]);
  return mm;
}

// The sequence's two PNGs in `out`: errors (or agreement with ViSP) and confidence over
// the frames, and the per-pass time breakdown; returns their file names.
json writePlots(const fs::path& out, const bench::SuiteSequence& s, const SequenceRun& run) {
  const std::array<int, 3> ours{30, 100, 200}, edge{220, 110, 30}, klt{60, 160, 60};
  std::vector<PlotPanel> panels;
  const std::vector<eval::TrackedPose>& visp = run.baselines[0].poses;
  std::vector<std::optional<Eigen::Isometry3d>> visp_poses;
  for (const auto& p : visp) visp_poses.emplace_back(p.cam_T_obj);
  if (!s.ground_truth.empty()) {
    const auto truth = eval::loadReferencePoses(s.ground_truth[0], run.times);
    PlotPanel p{"translation error against the ground truth", "mm", {{"ours", errorSeries(run.ours[0], truth), ours}}, {}};
    for (const BaselineRun& b : run.baselines)
      if (!b.poses.empty()) p.series.push_back({b.klt ? "ViSP edge+KLT" : "ViSP edge", errorSeries(b.poses, truth), b.klt ? klt : edge});
    panels.push_back(p);
  } else if (!visp.empty()) {
    panels.push_back({"distance between our and ViSP's (edge) positions (no ground truth)", "mm",
                      {{"ours - ViSP", errorSeries(run.ours[0], visp_poses), edge}}, {}});
  }
  std::vector<bool> lost;
  for (const auto& p : run.ours[0]) lost.push_back(p.lost);
  panels.push_back({"our confidence (lost frames shaded)", "", {{"confidence", run.confidence[0], ours}}, lost});
  const std::string over_time = s.name + "_over_time.png", passes = s.name + "_passes.png";
  writeLinePlot((out / over_time).string(), s.name + ": " + std::to_string(run.times.size()) + " frames", panels);
  std::vector<Bar> bars;
  // In execution order; host passes (no GPU time) by their CPU time.
  for (const std::string& name : run.pass_order) {
    const double gpu = bench::median(run.pass_gpu_ms.at(name));
    bars.push_back(gpu > 0 ? Bar{name + " (GPU)", gpu} : Bar{name + " (host)", bench::median(run.pass_cpu_ms.at(name))});
  }
  for (const char* stage : {"predict", "filter"})
    if (run.stage_ms.count(stage)) bars.push_back({std::string(stage) + " (host)", bench::median(run.stage_ms.at(stage))});
  writeBarChart((out / passes).string(), s.name + ": median time per frame and pass (GPU from timestamped frames)", "ms", bars);
  return {{"over_time", over_time}, {"passes", passes}};
}

std::string number(const json& v, const char* format) {
  if (!v.is_number()) return "-";
  char text[32];
  std::snprintf(text, sizeof text, format, v.get<double>());
  return text;
}

// Ours over a baseline's time, with the frames it covers where the baseline stopped
// before the sequence's end, or why there is none.
std::string ratioCell(const json& base, std::size_t frames) {
  if (base.contains("ratio_note")) return base["ratio_note"].get<std::string>();
  if (!base.contains("ratio_ours_to_baseline")) return "-";
  const std::string ratio = number(base["ratio_ours_to_baseline"], "%.2fx");
  const auto ran = base["frames"].get<std::size_t>();
  return ran < frames ? ratio + " (its first " + std::to_string(ran) + " frames)" : ratio;
}

// A model's short name for the summary: a scene object's name, else the file's stem.
std::string modelLabel(const json& model) {
  const std::string spec = model.get<std::string>();
  const auto hash = spec.rfind(".json#");
  return hash == std::string::npos ? fs::path(spec).stem().string() : spec.substr(hash + 6);
}

std::string summaryOf(const json& report) {
  std::string md = "# Benchmark suite `" + report["suite"].get<std::string>() + "`\n\n";
  const json& m = report["machine"];
  md += report["started"].get<std::string>() + " on " + m["device"].get<std::string>() + " (" + m["driver"].get<std::string>() + "), " +
        m.value("cpu", std::string("unknown CPU")) + ", " + std::to_string(m["cpus"].get<int>()) + " CPUs (" + m["host"].get<std::string>() + ")\n\n";
  md += "| sequence | frames | ours ms | ViSP edge ms | ours / edge | ViSP edge+KLT ms | ours / edge+KLT | lost frames | "
        "error mm (mean) | error deg (mean) | success 5 cm 5 deg | AUC (ADD) | edge error mm | edge+KLT error mm | agreement mm (median) |\n";
  md += "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  std::vector<double> ratios;
  std::string notes;  // after the table, which a line of text would cut in two
  for (const json& s : report["sequences"]) {
    for (const json& o : s["objects"]) {
      const json& b = s["baseline"];
      const json& k = s["baseline_klt"];
      const json none;
      const json& acc = o["accuracy"];
      md += "| " + s["name"].get<std::string>() + (s["objects"].size() > 1 ? " / " + modelLabel(o["model"]) : "") +
            " | " + std::to_string(s["frames"].get<int>()) + " | " + number(s["time_ms"]["median"], "%.2f") + " | " +
            number(b.contains("time_ms") ? b["time_ms"]["median"] : none, "%.2f") + " | " +
            ratioCell(b, s["frames"].get<std::size_t>()) + " | " + number(k.contains("time_ms") ? k["time_ms"]["median"] : none, "%.2f") + " | " +
            ratioCell(k, s["frames"].get<std::size_t>()) + " | " +
            std::to_string(o["lost_frames"].get<int>()) + " | " +
            number(acc.is_null() ? none : acc["translation_mm"]["mean"], "%.2f") + " | " +
            number(acc.is_null() ? none : acc["rotation_deg"]["mean"], "%.3f") + " | " +
            number(acc.is_null() ? none : json(100 * acc["success_5cm_5deg"].get<double>()), "%.0f %%") + " | " +
            number(acc.is_null() ? none : acc["auc_add"], "%.3f") + " | " +
            number(b.contains("accuracy") ? b["accuracy"]["translation_mm"]["mean"] : none, "%.2f") + " | " +
            number(k.contains("accuracy") ? k["accuracy"]["translation_mm"]["mean"] : none, "%.2f") + " | " +
            number(b.contains("agreement") ? b["agreement"]["translation_mm"]["median"] : none, "%.2f") + " |\n";
    }
    if (s["baseline"].contains("ratio_ours_to_baseline")) ratios.push_back(s["baseline"]["ratio_ours_to_baseline"].get<double>());
    for (const char* key : {"baseline", "baseline_klt"})
      if (s[key].contains("skipped"))
        notes += "- " + s["name"].get<std::string>() + ": " + s[key]["name"].get<std::string>() + " " + s[key]["skipped"].get<std::string>() + "\n";
    if (s.contains("acquisition_events")) {
      std::string list;
      for (const json& e : s["acquisition_events"]) {
        const std::string model = modelLabel(s["objects"][e["object"].get<std::size_t>()]["model"]);
        list += (list.empty() ? "" : ", ") + model + " " + e["event"].get<std::string>() + " at frame " + std::to_string(e["frame"].get<int>());
        if (e.contains("view")) list += " (view " + std::to_string(e["view"].get<int>()) + ", " + std::to_string(e["verified"].get<int>()) + " verified)";
      }
      notes += "- " + s["name"].get<std::string>() + " initialises itself: " + (list.empty() ? "no losses or finds" : list) + "\n";
      for (const json& o : s["objects"])
        if (o.contains("last_init_failure"))
          notes += "  - " + modelLabel(o["model"]) + ", last failed attempt: " + o["last_init_failure"].get<std::string>() + "\n";
    }
  }
  if (!notes.empty()) md += "\n" + notes;
  if (!ratios.empty()) md += "\nOverall: median ours / ViSP edge time " + number(json(bench::median(ratios)), "%.2fx") + " over " +
                             std::to_string(ratios.size()) + " sequences.\n";
  if (report["interrupted"].get<bool>()) {
    md += "\nInterrupted; not run:";
    for (const json& n : report["not_run"]) md += " " + n.get<std::string>();
    md += "\n";
  }
  return md;
}

// The worst finished sequence: the largest mean translation error where there is
// ground truth, else the lowest mean confidence. Returns its index, or -1.
int worstSequence(const json& report) {
  int worst = -1;
  double worst_error = -1, worst_confidence = 2;
  for (std::size_t i = 0; i < report["sequences"].size(); ++i) {
    const json& o = report["sequences"][i]["objects"][0];
    if (!o["accuracy"].is_null()) {
      const json& mean = o["accuracy"]["translation_mm"]["mean"];
      const double e = mean.is_number() ? mean.get<double>() : std::numeric_limits<double>::infinity();  // never found: worst
      if (e > worst_error) worst_error = e, worst = int(i);
    } else if (worst_error < 0 && o["confidence"]["mean"].get<double>() < worst_confidence) {
      worst_confidence = o["confidence"]["mean"].get<double>(), worst = int(i);
    }
  }
  return worst;
}

// Tracks `s` again drawing the overlay frames into OUTDIR/overlay_NAME, and encodes
// them as NAME.mp4 when ffmpeg is on the path. Returns what it wrote.
json writeOverlay(const BenchRunOptions& o, const bench::SuiteSequence& s) {
  TrackCommandOptions t;
  t.models = s.models, t.init_poses = s.init, t.camera = s.camera, t.fps = s.fps, t.timestamps = s.timestamps, t.device = o.device;
  const AutoInitSettings a = autoInitOf(s);
  t.init_models = a.models, t.views = a.views, t.reacquire = a.reacquire, t.lost_frames = a.lost_frames;
  if (s.frames.kind == bench::SuiteFrames::Kind::Images) t.images = s.frames.path, t.first = s.frames.first;
  else if (s.frames.kind == bench::SuiteFrames::Kind::Video) t.video = s.frames.path;
  else return {{"skipped", "overlays are drawn for image and video sequences"}};
  const fs::path dir = fs::path(o.out_dir) / ("overlay_" + s.name);
  fs::remove_all(dir);
  t.overlay_dir = dir.string();
  runTrack(t);
  json out = {{"sequence", s.name}, {"frames_dir", dir.filename().string()}};
  if (std::system("command -v ffmpeg > /dev/null 2>&1") == 0) {
    const fs::path mp4 = fs::path(o.out_dir) / (s.name + ".mp4");
    const std::string command = "ffmpeg -loglevel error -y -framerate " + std::to_string(s.fps) + " -i '" + (dir / "%06d.png").string() +
                                "' -pix_fmt yuv420p '" + mp4.string() + "'";
    if (std::system(command.c_str()) == 0) out["video"] = mp4.filename().string();
  }
  return out;
}

// A report before any sequence has run.
json emptyReport(const bench::Suite& suite) {
  json report;
  report["schema"] = "sensable-bench-report/1";
  report["suite"] = suite.name;
  report["suite_file"] = fs::absolute(suite.path).string();
  report["started"] = utcNow();
  report["interrupted"] = false;
  report["sequences"] = json::array();
  report["not_run"] = json::array();
  return report;
}

void writeReportFile(const fs::path& path, const std::string& text) {
  if (!writeFileAtomically(path, text)) throw InputError(path.string(), "output", "cannot be written");
}

void writeReport(const fs::path& out, const json& report) {
  writeReportFile(out / "report.json", report.dump(1) + "\n");
  writeReportFile(out / "summary.md", summaryOf(report));
}

json readReport(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return json();
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return json();
  }
}

// Runs each sequence in a child process, `jobs` at a time, and merges their reports.
int runInProcesses(const BenchRunOptions& o, const bench::Suite& suite, const std::atomic<bool>& stop) {
  const fs::path out(o.out_dir), jobs_dir = out / "jobs";
  json report = emptyReport(suite);
  report["jobs"] = o.jobs;
  std::map<pid_t, std::size_t> running;
  std::vector<int> status(suite.sequences.size(), -1);
  auto spawn = [&](std::size_t i) {
    const std::string name = suite.sequences[i].name, dir = (jobs_dir / name).string();
    fs::create_directories(dir);
    std::vector<std::string> args{"sensable", "bench", "run", suite.path, "--only", name, "-o", dir, "--baseline", o.baseline,
                                  "--frames", std::to_string(o.max_frames), "--timed-every", std::to_string(o.timed_every),
                                  "--no-overlay"};
    if (!o.device.empty()) args.insert(args.end(), {"--device", o.device});
    const pid_t pid = fork();
    if (pid < 0) throw Error("bench run: cannot start a job: fork failed");
    if (pid == 0) {
      const int log = open((dir + "/stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);  // the child's summary
      if (log >= 0) dup2(log, STDOUT_FILENO);
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv("/proc/self/exe", argv.data());
      _exit(127);
    }
    running[pid] = i;
  };
  std::size_t next = 0;
  while (next < suite.sequences.size() || !running.empty()) {
    while (!stop && next < suite.sequences.size() && running.size() < std::size_t(o.jobs)) spawn(next++);
    if (running.empty()) break;
    int st = 0;
    const pid_t pid = waitpid(-1, &st, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw Error("bench run: waiting for the jobs failed");
    }
    status[running.at(pid)] = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    running.erase(pid);
  }
  bool failed = false, interrupted = bool(stop);
  for (std::size_t i = 0; i < suite.sequences.size(); ++i) {
    const std::string& name = suite.sequences[i].name;
    const json child = readReport(jobs_dir / name / "report.json");
    if (!child.is_null() && report.find("machine") == report.end()) report["machine"] = child["machine"];
    if (!child.is_null() && status[i] == 0 && child["sequences"].size() == 1) {
      json s = child["sequences"][0];
      for (auto& [key, file] : s["plots"].items()) {  // the plots move up beside the merged report
        fs::rename(jobs_dir / name / file.get<std::string>(), out / file.get<std::string>());
        (void)key;
      }
      report["sequences"].push_back(s);
    } else {
      report["not_run"].push_back(name);
      interrupted = interrupted || status[i] == 130;
      failed = failed || (status[i] != 130 && status[i] != -1);
      if (status[i] > 0 && status[i] != 130)
        std::fprintf(stderr, "%s: its job failed (status %d); see %s\n", name.c_str(), status[i], (jobs_dir / name).c_str());
    }
  }
  if (report.find("machine") == report.end()) report["machine"] = {{"host", ""}, {"os", ""}, {"cpus", 0}, {"device", ""}, {"driver", ""}};
  report["interrupted"] = interrupted;
  if (const int worst = worstSequence(report); o.overlay && !interrupted && worst >= 0) {
    gpu::ContextOptions context_options;
    context_options.device = o.device;
    gpu::Context context(context_options);  // only to render a synthetic sequence whose cache went missing
    const auto& name = report["sequences"][std::size_t(worst)]["name"];
    for (const bench::SuiteSequence& s : suite.sequences)
      if (s.name == name) report["worst_overlay"] = writeOverlay(o, materialise(s, context));
  }
  writeReport(out, report);
  std::printf("%s", summaryOf(report).c_str());
  return interrupted ? 130 : (failed ? 1 : 0);
}

}  // namespace

int runBenchSuite(const BenchRunOptions& o, const std::atomic<bool>& stop, const FrameProgress& progress) {
  if (o.baseline != "visp" && o.baseline != "none") throw InputError("--baseline", o.baseline, "must be visp or none");
  if (o.jobs < 1) throw InputError("--jobs", std::to_string(o.jobs), "must be at least 1");
  bench::Suite suite = bench::loadSuite(o.suite);
  if (!o.only.empty()) {
    std::erase_if(suite.sequences, [&](const bench::SuiteSequence& s) { return s.name != o.only; });
    if (suite.sequences.empty()) throw InputError(o.suite, "--only", "has no sequence named '" + o.only + "'");
  }
  fs::create_directories(o.out_dir);
  if (o.jobs > 1 && suite.sequences.size() > 1) return runInProcesses(o, suite, stop);
  gpu::ContextOptions context_options;
  context_options.device = o.device;
  gpu::Context context(context_options);
  json report = emptyReport(suite);
  report["machine"] = machineJson(context);
  for (const auto& s : suite.sequences) report["not_run"].push_back(s.name);
  const fs::path out(o.out_dir);
  auto write = [&] { writeReport(out, report); };
  write();
  std::vector<bench::SuiteSequence> resolved;  // the finished sequences, synthetic ones as rendered
  for (const bench::SuiteSequence& entry : suite.sequences) {
    const auto t0 = std::chrono::steady_clock::now();
    const bench::SuiteSequence s = materialise(entry, context);
    resolved.push_back(s);
    TrackingInputs inputs = openTrackingInputs(sourceOf(s), track::parseTrackerConfig(s.config, s.where + ".config"));
    const Progress where{s.name, resolved.size() - 1, suite.sequences.size(), 0, expectedFrames(s, o.max_frames), 0};
    const SequenceRun run = runSequence(o, context, s, inputs, stop, progress, where);
    if (run.interrupted) {
      report["interrupted"] = true;
      write();
      std::fprintf(stderr, "interrupted during %s: %zu of %zu sequences written to %s\n", s.name.c_str(),
                   report["sequences"].size(), suite.sequences.size(), o.out_dir.c_str());
      return 130;
    }
    json result = sequenceJson(s, run, inputs);
    result["plots"] = writePlots(out, s, run);
    report["sequences"].push_back(result);
    report["not_run"].erase(report["not_run"].begin());
    write();
    std::fprintf(stderr, "%s: %zu frames in %.1f s\n", s.name.c_str(), run.times.size(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  if (const int worst = worstSequence(report); o.overlay && worst >= 0) {
    report["worst_overlay"] = writeOverlay(o, resolved[std::size_t(worst)]);
    write();
  }
  std::printf("%s", summaryOf(report).c_str());
  return 0;
}

}  // namespace sensable::tools
