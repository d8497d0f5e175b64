// The `sensable` command: device listing, tracking, synthetic sequences and benchmarks.
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <functional>
#include <utility>
#include <vector>

#include "engine/core/error.h"
#include "engine/core/host_info.h"
#include "engine/gpu/context.h"
#include "engine/gpu/device_selection.h"
#include "bench/access_bench.h"
#include "bench/perception_footsteps_bench.h"
#include "bench/visibility_bench.h"
#include "bench/footstep_bench.h"
#include "bench/overhead_bench.h"
#include "tools/calibrate_colours.h"
#include "bench/init_bench.h"
#include "bench/render_bench.h"
#include "bench/track_bench.h"
#include "tools/bench_run.h"
#include "tools/soak_command.h"
#include "tools/init_command.h"
#include "tools/sim_command.h"
#include "tools/perception_plots.h"
#include "tools/visibility_map_command.h"
#include "tools/cli_errors.h"
#include "tools/cli_options.h"
#include "tools/render_sequence.h"
#include "tools/track_command.h"

namespace {

std::atomic<bool> g_stop{false};  // set by SIGINT: a benchmark run ends after the current frame

std::string version(std::uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

int listDevices(const std::string& request) {
  using namespace sensable;
  const auto devices = gpu::Context::listDevices();
  std::size_t chosen = devices.size();
  std::string why_none;
  try {
    chosen = gpu::chooseDevice(devices, request);
  } catch (const Error& e) {
    why_none = e.what();
  }
  for (const auto& d : devices) {
    const auto& l = d.limits;
    std::printf("%s [%u] %s\n", d.index == chosen ? "*" : " ", d.index, d.name.c_str());
    std::printf("      type %s, Vulkan %s, driver %s\n", gpu::deviceTypeName(d.type), version(d.api_version).c_str(),
                d.driver.c_str());
    std::printf("      max 2D image %u, max storage buffer %u MiB, shared memory %u KiB, workgroup %u invocations\n",
                l.maxImageDimension2D, l.maxStorageBufferRange >> 20, l.maxComputeSharedMemorySize >> 10,
                l.maxComputeWorkGroupInvocations);
    std::printf("      push constants %u B, timestamp period %.3f ns, %s\n", l.maxPushConstantsSize, l.timestampPeriod,
                d.suitable() ? "suitable" : ("unsuitable: " + d.unsuitable_reason).c_str());
  }
  if (devices.empty()) std::printf("no Vulkan devices\n");
  std::printf("\nCPU: %s\n", sensable::hostInfo().describe().c_str());
  if (chosen == devices.size()) {
    std::fprintf(stderr, "sensable: error: %s\n", why_none.c_str());
    return 1;
  }
  std::printf("\n* = the device Sensable would use%s\n", request.empty() ? "" : (" for '" + request + "'").c_str());
  return 0;
}

// `bench run`, with a progress line: on a terminal, one line rewritten in place with
// the ETA; otherwise the runner's one line per sequence is all.
int runSuite(const sensable::tools::BenchRunOptions& options) {
  std::signal(SIGINT, [](int) { g_stop = true; });
  sensable::tools::FrameProgress bar;
  if (isatty(STDERR_FILENO))
    bar = [](const sensable::tools::Progress& p) {
      const double fps = p.seconds > 0 ? double(p.frame + 1) / p.seconds : 0;
      std::string eta = "";
      if (p.frames > 0 && fps > 0) eta = ", ETA " + std::to_string(int(double(p.frames - p.frame - 1) / fps)) + " s";
      std::fprintf(stderr, "\r[%zu/%zu] %s: frame %zu%s (%.0f fps%s)   ", p.index + 1, p.count, p.sequence.c_str(), p.frame + 1,
                   p.frames > 0 ? (" of " + std::to_string(p.frames)).c_str() : "", fps, eta.c_str());
      if (p.frames > 0 && p.frame + 1 == p.frames) std::fprintf(stderr, "\n");
    };
  return sensable::tools::runBenchSuite(options, g_stop, bar);
}

}  // namespace

int main(int argc, char** argv) {
  using sensable::tools::atLeast, sensable::tools::existingFile, sensable::tools::inRange, sensable::tools::oneOf, sensable::tools::positive;
  using sensable::tools::addDeviceOption, sensable::tools::addJsonOption;
  spdlog::set_level(spdlog::level::warn);
  CLI::App app{"Sensable: headless Vulkan perception and planning for humanoid robots"};
  app.require_subcommand(1);
  std::string device;
  CLI::App* devices = app.add_subcommand("devices", "list Vulkan devices, their limits and the one that would be chosen");
  devices->add_option("--device", device, "device request to resolve: index or name substring (also SENSABLE_DEVICE)");
  CLI::App* bench = app.add_subcommand("bench", "benchmarks");
  bench->require_subcommand(1);
  sensable::bench::FrontendBenchOptions frontend_options;
  CLI::App* frontend = bench->add_subcommand("frontend", "GPU image front end against OpenCV on the same cores");
  sensable::tools::addFrontendBenchOptions(*frontend, frontend_options);
  sensable::bench::OverheadBenchOptions overhead_options;
  CLI::App* overhead_bench = bench->add_subcommand("overhead", "overhead-camera segmentation and blobs against OpenCV");
  overhead_bench->add_option("--frames", overhead_options.frames, "timed frames per size (median reported)")->capture_default_str()->check(atLeast(1));
  overhead_bench->add_option("--open", overhead_options.open_radius, "opening radius, pixels")->capture_default_str()->check(inRange(0, 16));
  overhead_bench->add_option("--close", overhead_options.close_radius, "closing radius, pixels")->capture_default_str()->check(inRange(0, 16));
  overhead_bench->add_option("--cv-threads", overhead_options.cv_threads, "OpenCV threads (0: all cores)")->capture_default_str()->check(atLeast(0));
  addDeviceOption(*overhead_bench, overhead_options.device);
  addJsonOption(*overhead_bench, overhead_options.json_path);
  sensable::bench::RenderBenchOptions render_options;
  CLI::App* render_bench = bench->add_subcommand("render", "frames per second of textured scene rendering");
  render_bench->add_option("--scene", render_options.scene, "scene file")->capture_default_str();
  render_bench->add_option("--width", render_options.width, "image width")->capture_default_str()->check(inRange(1, 16384));
  render_bench->add_option("--height", render_options.height, "image height")->capture_default_str()->check(inRange(1, 16384));
  render_bench->add_option("--frames", render_options.frames, "timed frames (median reported)")->capture_default_str()->check(atLeast(1));
  addDeviceOption(*render_bench, render_options.device);
  addJsonOption(*render_bench, render_options.json_path);
  sensable::bench::AccessBenchOptions access_options;
  CLI::App* access_bench = bench->add_subcommand("access", "what a texel fetch and a storage-buffer load cost on this device");
  access_bench->add_option("--count", access_options.count, "output vec4s per pass")->capture_default_str()->check(inRange(1, double(sensable::bench::kMaxAccessCount)));
  access_bench->add_option("--frames", access_options.frames, "timed runs of each pass (median reported)")->capture_default_str()->check(atLeast(1));
  addDeviceOption(*access_bench, access_options.device);
  addJsonOption(*access_bench, access_options.json_path);
  sensable::bench::VisibilityBenchOptions visibility_options;
  CLI::App* visibility_bench =
      bench->add_subcommand("visibility", "the visibility engine's time per candidate viewpoint, and its error against the CPU reference");
  visibility_bench
      ->add_option_function<std::vector<std::string>>(
          "--scenes",
          [&visibility_options](const std::vector<std::string>& texts) {
            visibility_options.scenes.clear();
            for (const std::string& text : texts) {
              const std::size_t colon = text.rfind(':');
              if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
                throw sensable::InputError("--scenes", text, "expected SCENE.json:TARGET, e.g. cupboard.json:can");
              visibility_options.scenes.emplace_back(text.substr(0, colon), text.substr(colon + 1));
            }
          },
          "scenes and their targets, SCENE.json:TARGET (default stairs_brick.json:stairs cupboard.json:can table_top.json:cube)")
      ->delimiter(',');
  visibility_bench->add_option("--batches", visibility_options.batches, "candidates per batch")->delimiter(',')->check(inRange(1, 4096));
  sensable::tools::addSizesOption(visibility_bench, visibility_options.sizes, "160x120 320x240");
  visibility_bench->add_option("--runs", visibility_options.runs, "timed evaluations per case (median reported)")->capture_default_str()->check(atLeast(1));
  visibility_bench->add_option("--checked", visibility_options.checked, "candidates per case compared with the CPU reference")->capture_default_str()->check(atLeast(0));
  visibility_bench->add_option("--samples", visibility_options.samples, "cells per grid (0: the engine's default)")->capture_default_str()->check(inRange(0, 1048576));
  addDeviceOption(*visibility_bench, visibility_options.device);
  addJsonOption(*visibility_bench, visibility_options.json_path);
  sensable::bench::PerceptionFootstepsOptions perception_footsteps_options;
  CLI::App* perception_footsteps = bench->add_subcommand(
      "perception-footsteps", "thesis ch. 8: footstep plans that keep the target in view and unoccluded, against unaware plans");
  perception_footsteps->add_option("--scenarios", perception_footsteps_options.scenarios, "walking scenario files with a view: section (default: the thesis's)")
      ->delimiter(',')
      ->check(CLI::ExistingFile);
  perception_footsteps->add_option("--runs", perception_footsteps_options.runs, "plans per side (median time reported)")->capture_default_str()->check(atLeast(1));
  perception_footsteps
      ->add_option_function<std::string>(
          "--camera-size",
          [&perception_footsteps_options](const std::string& text) {
            const auto [w, h] = sensable::tools::parseSize(text, "--camera-size");
            perception_footsteps_options.walk.width = w, perception_footsteps_options.walk.height = h;
          },
          "the head camera's frames in the closed loop, WIDTHxHEIGHT (default 640x480)");
  std::string perception_plots_dir;
  perception_footsteps->add_option("--plots", perception_plots_dir, "write the cost and closed-loop charts (PNG) into this directory");
  perception_footsteps->add_flag("!--no-closed-loop", perception_footsteps_options.closed_loop, "plan only: do not walk the plans with the head camera and tracker");
  addDeviceOption(*perception_footsteps, perception_footsteps_options.device);
  addJsonOption(*perception_footsteps, perception_footsteps_options.json_path);
  sensable::tools::RenderSequenceOptions sequence_options;
  CLI::App* sequence = app.add_subcommand("render-sequence", "render a scene along a camera trajectory, with ground truth");
  sensable::tools::addRenderSequenceOptions(*sequence, sequence_options);
  sensable::bench::TrackBenchOptions track_bench_options;
  CLI::App* track_bench =
      bench->add_subcommand("track", "the tracker's per-subtask times (thesis Table 6.1), and the real cube beside ViSP");
  track_bench->add_option("--frames", track_bench_options.frames, "timed frames per size")->capture_default_str()->check(atLeast(5));
  track_bench->add_option("--nodes", track_bench_options.target_nodes, "control nodes to aim for")->capture_default_str()->check(atLeast(1));
  addDeviceOption(*track_bench, track_bench_options.device);
  track_bench->add_flag("!--no-cube", track_bench_options.visp_cube, "skip the real ViSP cube sequence and its ViSP baseline");
  track_bench->add_option("--sweep", track_bench_options.sweep, "node counts to aim for, e.g. 100,350,1000: fixed cost and per-node slope, ours and ViSP's")
      ->delimiter(',')->check(atLeast(1));
  track_bench->add_option("--config", track_bench_options.tracker_config, "our tracker's settings (YAML, as tools/tracker_defaults.yaml)")
      ->check(existingFile());
  addJsonOption(*track_bench, track_bench_options.json_path);
  sensable::tools::addSizesOption(track_bench, track_bench_options.sizes);
  sensable::bench::InitBenchOptions init_bench_options;
  CLI::App* init_bench = bench->add_subcommand("init", "GPU SIFT per subtask (thesis Table 6.2) beside cv::SIFT on the same cores");
  init_bench->add_option("--runs", init_bench_options.runs, "timed runs per size, alternating with OpenCV")->capture_default_str()->check(atLeast(1));
  init_bench->add_flag("!--no-upsample", init_bench_options.upsample, "start both at the image's own size, not doubled");
  init_bench->add_option("--image", init_bench_options.image, "gray input image (default: the ViSP cube's first frame)");
  addDeviceOption(*init_bench, init_bench_options.device);
  addJsonOption(*init_bench, init_bench_options.json_path);
  init_bench->add_option("--trials", init_bench_options.trials, "random-pose initialisations per scene (0: SIFT only)")->capture_default_str()->check(atLeast(0));
  init_bench->add_option("--views", init_bench_options.views, "model views per object (0: the cases' own, 32)")->capture_default_str()->check(atLeast(0));
  sensable::tools::addSizesOption(init_bench, init_bench_options.sizes);
  sensable::bench::FootstepBenchOptions footstep_options;
  CLI::App* footstep_bench = bench->add_subcommand("footstep", "footstep planning time and cost against optimal A* (room, stairs)");
  footstep_bench->add_option("--runs", footstep_options.runs, "timed plans per case")->capture_default_str()->check(atLeast(1));
  footstep_bench->add_option("--budget", footstep_options.budget, "the anytime planner's budget per plan, s")->capture_default_str()->check(positive());
  footstep_bench->add_option("--optimal-budget", footstep_options.optimal_budget, "plain A*'s budget for the reference, s")
      ->capture_default_str()->check(positive());
  footstep_bench->add_option("--lattice", footstep_options.lattice, "foothold lattice, m (both planners)")->capture_default_str()->check(inRange(0.001, 0.1));
  footstep_bench->add_option("--yaw-bins", footstep_options.yaw_bins, "heading bins (both planners)")->capture_default_str()->check(inRange(4, 720));
  footstep_bench->add_flag("--euclidean", footstep_options.euclidean, "the anytime planner uses the Euclidean heuristic");
  footstep_bench->add_option("--weight", footstep_options.weight, "plain weighted A* with this weight instead of the anytime search")->check(atLeast(1));
  footstep_bench->add_option("--anytime-weight", footstep_options.anytime_weight, "the anytime search's first weight")->check(atLeast(1));
  footstep_bench->add_option("--anytime-step", footstep_options.anytime_step, "how much the anytime search lowers its weight")->check(positive());
  addDeviceOption(*footstep_bench, footstep_options.device);
  addJsonOption(*footstep_bench, footstep_options.json_path);
  sensable::tools::BenchRunOptions run_options;
  CLI::App* run_bench = bench->add_subcommand("run", "a benchmark suite of recorded sequences, ours beside ViSP; report in OUTDIR");
  run_bench->add_option("suite", run_options.suite, "the suite file (YAML, see bench/suite.h)")->required();
  run_bench->add_option("-o,--out", run_options.out_dir, "where report.json and summary.md go")->capture_default_str();
  run_bench->add_option("--baseline", run_options.baseline, "visp or none")->capture_default_str()->check(oneOf({"visp", "none"}));
  run_bench->add_option("--frames", run_options.max_frames, "at most this many frames per sequence (0: all)")->capture_default_str()->check(atLeast(0));
  run_bench->add_option("--timed-every", run_options.timed_every, "one frame in this many with per-pass GPU timestamps")
      ->capture_default_str()->check(atLeast(1));
  addDeviceOption(*run_bench, run_options.device);
  run_bench->add_option("--jobs", run_options.jobs, "sequences run at once, in child processes")->capture_default_str()->check(inRange(1, 64));
  run_bench->add_option("--only", run_options.only, "run just this sequence of the suite");
  run_bench->add_flag("!--no-overlay", run_options.overlay, "do not draw the worst sequence's overlay frames");
  sensable::tools::SoakCommandOptions soak_options;
  CLI::App* soak = bench->add_subcommand("soak", "memory over 100,000 tracker frames and 10,000 footstep replans: RSS and GPU allocator");
  sensable::tools::addSoakOptions(*soak, soak_options);
  sensable::tools::TrackCommandOptions track_options;
  CLI::App* track = app.add_subcommand("track", "track models through an image sequence");
  sensable::tools::addTrackOptions(*track, track_options);
  sensable::tools::InitCommandOptions init_options;
  CLI::App* init = app.add_subcommand("init", "find a textured model's pose in one image (SIFT against rendered views, POSIT)");
  sensable::tools::addInitOptions(*init, init_options);
  sensable::tools::PhotoTextureOptions photo_options;
  CLI::App* photo = app.add_subcommand("photo-texture", "texture a model from a photo at a known pose (the thesis's photo matching)");
  sensable::tools::addPhotoTextureOptions(*photo, photo_options);
  sensable::tools::CalibrateColoursOptions colours_options;
  CLI::App* colours = app.add_subcommand("calibrate-colours", "sample the overhead camera's marker colour classes from a UYVY frame");
  sensable::tools::addCalibrateColoursOptions(*colours, colours_options);
  sensable::tools::VisibilityMapCommandOptions map_options;
  CLI::App* visibility_map =
      app.add_subcommand("visibility-map", "what the head camera would see of a target from the floor: costs and predicted deviation");
  sensable::tools::addVisibilityMapOptions(*visibility_map, map_options);
  CLI::App* sim = app.add_subcommand("sim", "closed-loop simulations");
  sim->require_subcommand(1);
  sensable::tools::SimWalkOptions walk_options;
  CLI::App* walk = sim->add_subcommand("walk", "walk a scenario with footstep replanning every step; log and pictures in OUTDIR");
  sensable::tools::addSimWalkOptions(*walk, walk_options);
  if (const int status = sensable::tools::parseCommandLine(app, argc, argv, "sensable"); status >= 0) return status;

  // One row per command: what runs when it was given.
  const std::vector<std::pair<CLI::App*, std::function<int()>>> commands{
      {devices, [&] { return listDevices(device.empty() ? sensable::gpu::Context::requestedDevice({}) : device); }},
      {frontend, [&] { return sensable::bench::runFrontendBench(frontend_options); }},
      {render_bench, [&] { return sensable::bench::runRenderBench(render_options); }},
      {access_bench, [&] { return sensable::bench::runAccessBench(access_options); }},
      {visibility_bench, [&] { return sensable::bench::runVisibilityBench(visibility_options); }},
      {perception_footsteps,
       [&] {
         const int status = sensable::bench::runPerceptionFootstepsBench(perception_footsteps_options);
         if (status == 0 && !perception_plots_dir.empty())
           std::printf("%s", sensable::tools::writePerceptionPlots(perception_footsteps_options.json_path, perception_plots_dir).c_str());
         return status;
       }},
      {overhead_bench, [&] { return sensable::bench::runOverheadBench(overhead_options); }},
      {track_bench, [&] { return sensable::bench::runTrackBench(track_bench_options); }},
      {init_bench, [&] { return sensable::bench::runInitBench(init_bench_options); }},
      {footstep_bench, [&] { return sensable::bench::runFootstepBench(footstep_options); }},
      {soak, [&] { return sensable::tools::runSoakCommand(soak_options); }},
      {run_bench, [&] { return runSuite(run_options); }},
      {sequence, [&] { return sensable::tools::runRenderSequence(sequence_options); }},
      {track, [&] { return sensable::tools::runTrack(track_options); }},
      {init, [&] { return sensable::tools::runInit(init_options); }},
      {photo, [&] { return sensable::tools::runPhotoTexture(photo_options); }},
      {colours, [&] { return sensable::tools::runCalibrateColours(colours_options); }},
      {walk, [&] { return sensable::tools::runSimWalk(walk_options); }},
      {visibility_map, [&] { return sensable::tools::runVisibilityMap(map_options); }},
  };
  return sensable::tools::runGuarded("sensable", [&]() -> int {
    for (const auto& [command, run] : commands)
      if (command->parsed()) return run();
    return 1;
  });
}
