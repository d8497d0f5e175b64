// Choosing each image pass's lane layout by measuring both on this device. Which
// one wins depends on the CPU under lavapipe (how its gathers and border branches
// cost), so it is measured once per device, driver, CPU and frame shape, not
// inferred from the device type.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <vector>

#include "engine/graph/frame_graph.h"
#include "engine/image/frontend_impl.h"

namespace sensable::image {
namespace {

constexpr int kRounds = 5;  // timed frames per layout, alternating, after one warm-up each

// A textured test frame: blocks of varied brightness with fine noise inside, so that
// every pass (hysteresis included) has work in every part of the image. Every byte
// of every plane is filled: any byte pattern is a valid frame of any format.
std::vector<std::uint8_t> syntheticFrame(const FrontendConfig& config) {
  std::vector<std::uint8_t> bytes(frameBytes(config.format, config.width, config.height));
  const auto width = static_cast<std::size_t>(config.width);
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const std::size_t x = i % width, y = i / width;
    std::uint32_t h = static_cast<std::uint32_t>((x / 24) * 73856093u ^ (y / 24) * 19349663u);
    std::uint32_t n = static_cast<std::uint32_t>(i * 2654435761u);
    bytes[i] = static_cast<std::uint8_t>((h >> 7) % 200 + (n >> 28));
  }
  return bytes;
}

bool isBlockGridPass(const std::string& name) {
  for (const char* pass : kBlockGridPasses)
    if (name == pass) return true;
  return false;
}

}  // namespace

std::map<std::string, gpu::MeasuredForm> measureLaneLayouts(gpu::Context& context, const FrontendConfig& config) {
  const auto started = std::chrono::steady_clock::now();
  FrontendConfig probe = config;
  probe.extend = nullptr;
  probe.frames_in_flight = 1;
  probe.outputs = kOutputEdges | (config.outputs & kOutputRgba);  // the same passes, the least readback
  std::vector<std::unique_ptr<Frontend>> layouts;
  for (const gpu::FormPolicy forced : {gpu::FormPolicy::First, gpu::FormPolicy::Second}) {
    probe.pass_forms = forced;
    layouts.push_back(std::make_unique<Frontend>(context, probe));
  }
  const std::vector<std::uint8_t> frame = syntheticFrame(config);
  // samples[pass][layout]: GPU time per frame; frame wall time stands in where the
  // device has no timestamps.
  std::map<std::string, std::vector<std::vector<double>>> samples;
  for (int round = -1; round < kRounds; ++round)
    for (std::size_t layout = 0; layout < layouts.size(); ++layout) {
      layouts[layout]->process(frame);
      if (round < 0) continue;  // warm-up: caches, first-use allocations
      const graph::FrameTimings& t = layouts[layout]->timings();
      for (const graph::PassTiming& pass : t.passes) {
        if (!isBlockGridPass(pass.name)) continue;
        auto& per_layout = samples[pass.name];
        per_layout.resize(layouts.size());
        per_layout[layout].push_back(pass.gpu_ms > 0 ? pass.gpu_ms : t.wall_ms);
      }
    }
  std::map<std::string, gpu::MeasuredForm> chosen;
  std::string summary;
  for (const auto& [pass, per_layout] : samples) {
    chosen[pass] = gpu::fastestForm(per_layout);
    const auto& m = chosen[pass];
    summary += fmt::format(" {} {} ({:.3f} / {:.3f} ms)", pass, m.form ? "down" : "rows", m.median_ms[0], m.median_ms[1]);
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  spdlog::info("front end {}x{}: lane layouts measured in {:.0f} ms:{}", config.width, config.height, ms, summary);
  return chosen;
}

}  // namespace sensable::image
