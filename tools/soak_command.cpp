#include "tools/soak_command.h"

#include <CLI/CLI.hpp>

#include <cstdio>

#include "tools/cli_errors.h"
#include "tools/cli_options.h"
#include "tools/plots.h"

namespace sensable::tools {
namespace {

// Two panels per phase over its samples: RSS, and the GPU allocator's totals, each
// above the first settled sample after the warm-up, where a leak shows as a rise.
void writeSoakPlot(const bench::SoakReport& report, const std::string& path) {
  std::vector<PlotPanel> panels;
  for (const bench::SoakPhase& phase : report.phases) {
    if (phase.samples.empty() || phase.settled.size() <= phase.warmUp()) continue;
    const bench::SoakSample& base = phase.settled[phase.warmUp()];
    const long warm_up_end = base.count;
    PlotSeries rss{"RSS", {}, {200, 40, 40}}, in_use{"GPU in use", {}, {40, 90, 200}}, reserved{"GPU reserved", {}, {40, 160, 60}};
    std::vector<bool> warm_up;
    for (std::size_t i = 0; i < phase.samples.size(); ++i) {
      const bench::SoakSample& s = phase.samples[i];
      rss.values.push_back(s.rss_mib - base.rss_mib);
      in_use.values.push_back(s.gpu_in_use_mib - base.gpu_in_use_mib), reserved.values.push_back(s.gpu_reserved_mib - base.gpu_reserved_mib);
      warm_up.push_back(s.count < warm_up_end);
    }
    const std::string every = phase.samples.size() > 1 ? std::to_string(phase.samples[1].count - phase.samples[0].count) : "?";
    const std::string of = phase.name + " (a sample every " + every + ", warm-up shaded): ";
    panels.push_back({of + "resident memory above the warm-up's end (" + std::to_string(int(base.rss_mib)) + " MiB)", "MiB", {rss}, warm_up});
    panels.push_back({of + "GPU memory above the warm-up's end", "MiB", {in_use, reserved}, warm_up});
  }
  writeLinePlot(path, "sensable bench soak", panels);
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
