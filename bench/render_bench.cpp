#include "bench/render_bench.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>

#include "bench/bench_util.h"
#include "engine/core/error.h"
#include "engine/gpu/context.h"
#include "engine/graph/frame_graph.h"
#include "engine/render/renderer.h"
#include "engine/render/scene.h"
#include "engine/render/sequence.h"
#include "engine/render/trajectory.h"

namespace sensable::bench {

int runRenderBench(const RenderBenchOptions& o) {
  if (o.frames < 1) throw InputError("bench render", "--frames", "must be at least 1");
  const render::Scene scene = render::loadScene(o.scene);
  gpu::ContextOptions context_options;
  context_options.device = o.device;
  gpu::Context context(context_options);
  render::Renderer renderer(context, {o.width, o.height, render::kRenderColour | render::kRenderDepth});
  std::vector<int> ids;
  for (const auto& m : scene.models) ids.push_back(renderer.addModel(m));
  std::vector<render::Instance> instances;
  for (const auto& obj : scene.objects) instances.push_back({ids[std::size_t(obj.model)], obj.world_T_object, obj.id});
  render::TrajectoryOptions traj;
  traj.target = render::sceneTarget(scene);
  const auto samples = render::makeTrajectory(traj);
  const geometry::CameraModel camera{o.width, o.height, 0.94 * o.width, 0.94 * o.width, (o.width - 1) / 2.0, (o.height - 1) / 2.0, {}};
  std::vector<double> wall;
  std::map<std::string, std::vector<double>> passes;
  std::size_t triangles = 0;
  for (const auto& obj : scene.objects) triangles += scene.models[std::size_t(obj.model)].triangleCount();
  for (int i = 0; i < o.frames + 3; ++i) {
    const auto& s = samples[std::size_t(i) % samples.size()];
    const auto t0 = std::chrono::steady_clock::now();
    (void)renderer.render(render::PerspectiveView{camera, s.world_T_cam.inverse(), 0.05, 50}, instances);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (i < 3) continue;
    wall.push_back(ms);
    for (const auto& p : renderer.timings().passes) passes[p.name].push_back(p.gpu_ms);
  }
  const auto& device = context.deviceInfo();
  std::printf("%s\nscene %s: %zu objects, %zu triangles, %dx%d textured colour + depth, %d frames\n\n",
              machineLine(device.name, device.driver).c_str(), scene.source.c_str(), scene.objects.size(), triangles, o.width,
              o.height, o.frames);
  std::printf("  %-22s %12s\n", "pass", "median ms");
  nlohmann::json json;
  json["machine"] = machineJson(device.name, device.driver);
  json["scene"] = scene.source;
  json["width"] = o.width;
  json["height"] = o.height;
  json["frames"] = o.frames;
  json["triangles"] = triangles;
  for (const auto& [name, v] : passes) {
    std::printf("  %-22s %12.3f\n", name.c_str(), median(v));
    json["gpu_pass_ms"][name] = median(v);
  }
  const double frame_ms = median(wall);
  std::printf("  %-22s %12.3f  (submit, render, read back colour and depth, wait)\n", "wall per frame", frame_ms);
  std::printf("  frames per second     %12.1f\n", 1000.0 / frame_ms);
  json["wall_ms"] = frame_ms;
  json["fps"] = 1000.0 / frame_ms;
  writeJson(json, o.json_path);
  return 0;
}

}  // namespace sensable::bench
