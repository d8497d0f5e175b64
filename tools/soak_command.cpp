#include "tools/soak_command.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>

#include "tools/cli_errors.h"
#include "tools/cli_options.h"
#include "tools/plots.h"

namespace sensable::tools {
namespace {

// Two panels per phase over its samples: RSS, and the GPU allocator's totals, each
// above the phase's lowest sample (the plots start at zero), where a leak shows as
// a rise. The warm-up is shaded.
void writeSoakPlot(const bench::SoakReport& report, const std::string& path) {
  std::vector<PlotPanel> panels;
  for (const bench::SoakPhase& phase : report.phases) {
    if (phase.samples.empty() || phase.settled.size() <= phase.warmUp()) continue;
    const long warm_up_end = phase.settled[phase.warmUp()].count;
    double rss_low = phase.samples.front().rss_mib, in_use_low = phase.samples.front().gpu_in_use_mib,
           reserved_low = phase.samples.front().gpu_reserved_mib;
    for (const bench::SoakSample& s : phase.samples)
      rss_low = std::min(rss_low, s.rss_mib), in_use_low = std::min(in_use_low, s.gpu_in_use_mib),
      reserved_low = std::min(reserved_low, s.gpu_reserved_mib);
    PlotSeries rss{"RSS", {}, {200, 40, 40}}, in_use{"in use", {}, {40, 90, 200}}, reserved{"reserved", {}, {40, 160, 60}};
    std::vector<bool> warm_up;
    for (const bench::SoakSample& s : phase.samples) {
      rss.values.push_back(s.rss_mib - rss_low);
      in_use.values.push_back(s.gpu_in_use_mib - in_use_low), reserved.values.push_back(s.gpu_reserved_mib - reserved_low);
      warm_up.push_back(s.count < warm_up_end);
    }
    panels.push_back({phase.name + ": RSS above its lowest of " + std::to_string(int(rss_low)), "MiB", {rss}, warm_up});
    panels.push_back({phase.name + ": GPU memory above its lowest", "MiB", {in_use, reserved}, warm_up});
  }
  writeLinePlot(path, "sensable bench soak", panels, "sample of its phase");
  std::printf("wrote %s\n", path.c_str());
}

}  // namespace

void addSoakOptions(CLI::App& c, SoakCommandOptions& o) {
  c.add_option("--frames", o.soak.frames, "tracker frames")->capture_default_str()->check(atLeast(2));
  c.add_option("--replans", o.soak.replans, "footstep replans")->capture_default_str()->check(atLeast(2));
  c.add_option("--frame-every", o.soak.frame_every, "a sample every this many frames")->capture_default_str()->check(atLeast(1));
  c.add_option("--replan-every", o.soak.replan_every, "a sample every this many replans")->capture_default_str()->check(atLeast(1));
  c.add_option("--size", o.soak.width, "tracker frame width (the height is 3/4 of it)")->capture_default_str()->check(inRange(64, 4096));
  addDeviceOption(c, o.soak.device);
  addJsonOption(c, o.soak.json_path);
  c.add_option("--plot", o.plot_path, "where to draw them (PNG)")->capture_default_str();
}

int runSoakCommand(const SoakCommandOptions& options) {
  bench::SoakOptions o = options.soak;
  o.height = o.width * 3 / 4;
  const bench::SoakReport report = bench::runSoak(o);
  writeSoakPlot(report, options.plot_path);
  return report.passed() ? 0 : 1;
}

}  // namespace sensable::tools
