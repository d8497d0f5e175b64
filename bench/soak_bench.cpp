#include "bench/soak_bench.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <malloc.h>

#include <algorithm>
#include <cstdio>

#include "bench/bench_util.h"
#include "bench/walk_scenario.h"
#include "bench/walk_sim.h"
#include "engine/core/error.h"
#include "engine/core/host_info.h"
#include "engine/gpu/context.h"
#include "engine/gpu/memory.h"
#include "engine/render/renderer.h"
#include "engine/render/scene.h"
#include "engine/render/sequence.h"
#include "engine/render/trajectory.h"
#include "engine/track/tracker.h"

namespace sensable::bench {
namespace {

constexpr double kMiB = 1024.0 * 1024.0;
constexpr double kRssLimitMiB = 1.0;

// RSS after handing the allocator's free memory back (glibc's malloc_trim): a replan
// frees tens of MiB of search nodes, which glibc may keep or return, and RSS swung
// by 40 MiB between samples without it. What is left is what the process holds.
SoakSample sample(long count, gpu::Context& context) {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
  const gpu::MemoryStats m = context.memory().stats();
  return {count, double(residentBytes()) / kMiB, double(m.in_use) / kMiB, double(m.reserved) / kMiB, m.blocks, m.live_allocations};
}

void report(const SoakPhase& phase, const SoakSample& s) {
  std::printf("  %-16s %8ld  RSS %8.2f MiB  GPU %8.2f MiB in use, %8.2f MiB in %zu blocks, %zu allocations\n", phase.name.c_str(), s.count,
              s.rss_mib, s.gpu_in_use_mib, s.gpu_reserved_mib, s.gpu_blocks, s.gpu_allocations);
  std::fflush(stdout);
}

// The white stairs along the first 4 s of the semicircle and back, so that the
// sequence loops without a jump; grey frames, rendered once.
struct LoopedSequence {
  std::vector<cv::Mat> frames;
  Eigen::Isometry3d first_pose;
  render::Model model;
};

LoopedSequence stairsSequence(gpu::Context& context, const geometry::CameraModel& camera) {
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/stairs_white.json");
  const auto& stairs = scene.objects[std::size_t(scene.findObject("stairs"))];
  render::Renderer renderer(context, {camera.width, camera.height, render::kRenderColour});
  std::vector<render::Instance> instances;
  for (const auto& o : scene.objects) instances.push_back({renderer.addModel(scene.models[std::size_t(o.model)]), o.world_T_object, o.id});
  render::TrajectoryOptions t;
  t.target = render::sceneTarget(scene);
  t.fps = 30;
  const auto samples = render::makeTrajectory(t);
  const std::size_t half = std::min<std::size_t>(120, samples.size());
  LoopedSequence out;
  out.model = scene.models[std::size_t(stairs.model)];
  out.first_pose = samples[0].world_T_cam.inverse() * stairs.world_T_object;
  for (std::size_t i = 0; i < half; ++i) {
    const auto r = renderer.render(render::PerspectiveView{camera, samples[i].world_T_cam.inverse(), 0.05, 50}, instances);
    cv::Mat gray;
    cv::cvtColor(cv::Mat(camera.height, camera.width, CV_8UC4, const_cast<std::uint8_t*>(r.rgba.data())), gray, cv::COLOR_RGBA2GRAY);
    out.frames.push_back(gray);
  }
  out.frames.reserve(2 * half - 2);
  for (std::size_t i = half - 2; i >= 1; --i) out.frames.push_back(out.frames[i]);  // shares the pixels
  return out;
}

SoakPhase soakTracker(gpu::Context& context, const SoakOptions& o) {
  const geometry::CameraModel camera{o.width, o.height, 0.94 * o.width, 0.94 * o.width, (o.width - 1) / 2.0, (o.height - 1) / 2.0, {}};
  const LoopedSequence sequence = stairsSequence(context, camera);
  track::TrackerConfig config;
  config.camera = camera;
  track::Tracker tracker(context, config, {{"stairs", sequence.model, sequence.first_pose}});
  SoakPhase phase{"tracker", {}, {}};
  long lost = 0;
  for (long f = 0; f < o.frames; ++f) {
    const cv::Mat& gray = sequence.frames[std::size_t(f) % sequence.frames.size()];
    lost += tracker.track({gray.data, gray.total()}, double(f) / 30.0)[0].state == track::TrackState::Lost;
    if ((f + 1) % o.frame_every == 0) report(phase, phase.samples.emplace_back(sample(f + 1, context)));
  }
  phase.settled = phase.samples;
  if (lost) std::printf("  (the tracker lost the stairs in %ld frames)\n", lost);
  return phase;
}

SoakPhase soakReplans(gpu::Context& context, const SoakOptions& o) {
  WalkScenario s = loadWalkScenario(std::string(SENSABLE_SCENES_DIR) + "/walk/asimo_room.yaml");
  // The same replans on any machine; 5,000 expansions each (0.5 s at 10,000 a
  // second, a fifth of the walk tests' rate), so that 10,000 take minutes, not an hour.
  s.budget.clock = PlanningBudget::Clock::Simulated;
  s.budget.expansion_rate = 10'000;
  const maps::GridMap terrain = flatTerrain(s);
  SoakPhase phase{"footstep replans", {}, {}};
  long replans = 0;
  const StepObserver count = [&](const WalkStep&) {  // the planner runs every step cycle
    if (++replans % o.replan_every == 0) report(phase, phase.samples.emplace_back(sample(replans, context)));
  };
  for (int run = 0; replans < o.replans; ++run) {
    simulateWalk(s, terrain, run, {}, count);
    phase.settled.push_back(sample(replans, context));
  }
  return phase;
}

nlohmann::json toJson(const SoakPhase& p) {
  nlohmann::json samples = nlohmann::json::array();
  for (const SoakSample& s : p.samples)
    samples.push_back({{"count", s.count}, {"rss_mib", s.rss_mib}, {"gpu_in_use_mib", s.gpu_in_use_mib}, {"gpu_reserved_mib", s.gpu_reserved_mib},
                       {"gpu_blocks", s.gpu_blocks}, {"gpu_allocations", s.gpu_allocations}});
  nlohmann::json settled = nlohmann::json::array();
  for (const SoakSample& s : p.settled) settled.push_back({{"count", s.count}, {"rss_mib", s.rss_mib}, {"gpu_reserved_mib", s.gpu_reserved_mib}});
  return {{"phase", p.name}, {"warm_up_settled_samples", p.warmUp()}, {"rss_growth_mib", p.rss_growth_mib()}, {"gpu_growth_mib", p.gpu_growth_mib()},
          {"passed", p.passed()}, {"samples", samples}, {"settled", settled}};
}

}  // namespace

namespace {

// The median of `field` over settled samples [begin, end).
template <typename Field>
double medianOf(const std::vector<SoakSample>& settled, std::size_t begin, std::size_t end, Field field) {
  std::vector<double> v;
  for (std::size_t i = begin; i < end; ++i) v.push_back(field(settled[i]));
  return median(v);
}

// The median of the last tenth of the settled samples above that of the first tenth
// after the warm-up: a leak raises it, while a page the allocator trims and takes
// back (RSS steps of 1 MiB either way, seen on the tracker) does not.
template <typename Field>
double growth(const std::vector<SoakSample>& settled, std::size_t warm_up, Field field) {
  if (settled.size() <= warm_up) return 0;
  const std::size_t tenth = std::max<std::size_t>(1, (settled.size() - warm_up) / 10);
  return std::max(0.0, medianOf(settled, settled.size() - tenth, settled.size(), field) - medianOf(settled, warm_up, warm_up + tenth, field));
}

}  // namespace

double SoakPhase::rss_growth_mib() const {
  return growth(settled, warmUp(), [](const SoakSample& s) { return s.rss_mib; });
}

double SoakPhase::gpu_growth_mib() const {
  return std::max(growth(settled, warmUp(), [](const SoakSample& s) { return s.gpu_in_use_mib; }),
                  growth(settled, warmUp(), [](const SoakSample& s) { return s.gpu_reserved_mib; }));
}

bool SoakPhase::passed() const { return settled.size() > warmUp() && rss_growth_mib() < kRssLimitMiB && gpu_growth_mib() == 0; }

bool SoakReport::passed() const {
  return std::all_of(phases.begin(), phases.end(), [](const SoakPhase& p) { return p.passed(); });
}

SoakReport runSoak(const SoakOptions& o) {
  if (o.frames < 1 || o.replans < 1 || o.frame_every < 1 || o.replan_every < 1)
    throw InputError("bench soak", "--frames/--replans/--every", "must be positive");
  if (o.frames / o.frame_every < 2 || o.replans / o.replan_every < 2)
    throw InputError("bench soak", "--frames/--replans", "must give at least two samples each (one after the warm-up)");
  gpu::ContextOptions options;
  options.device = o.device;
  gpu::Context context(options);
  const auto& device = context.deviceInfo();
  std::printf("%s\nsoak: the tracker for %ld frames (%dx%d), then %ld footstep replans in the ASIMO room\n\n",
              machineLine(device.name, device.driver).c_str(), o.frames, o.width, o.height, o.replans);
  SoakReport r;
  r.phases.push_back(soakTracker(context, o));
  r.phases.push_back(soakReplans(context, o));

  std::printf("\n  %-16s %8s %8s %16s %16s %14s  %s\n", "phase", "samples", "settled", "RSS growth MiB", "GPU growth MiB", "RSS range MiB",
              "verdict");
  for (const SoakPhase& p : r.phases) {
    double low = 1e300, high = 0;
    for (const SoakSample& s : p.samples) low = std::min(low, s.rss_mib), high = std::max(high, s.rss_mib);
    std::printf("  %-16s %8zu %8zu %16.3f %16.3f %6.1f-%6.1f  %s\n", p.name.c_str(), p.samples.size(), p.settled.size(), p.rss_growth_mib(),
                p.gpu_growth_mib(), low, high, p.passed() ? "ok" : "GROWS");
  }
  std::printf("  (growth: of the settled samples after a warm-up of their first tenth, the median of the last tenth above that of the first;\n"
              "   settled: every tracker sample, and for the replans each one between two walk runs; limits %.0f MiB RSS, 0 GPU)\n",
              kRssLimitMiB);
  nlohmann::json json;
  json["machine"] = machineJson(device.name, device.driver);
  json["options"] = {{"frames", o.frames}, {"replans", o.replans}, {"frame_every", o.frame_every}, {"replan_every", o.replan_every},
                     {"width", o.width}, {"height", o.height}};
  for (const SoakPhase& p : r.phases) json["phases"].push_back(toJson(p));
  json["passed"] = r.passed();
  writeJson(json, o.json_path);
  return r;
}

}  // namespace sensable::bench
