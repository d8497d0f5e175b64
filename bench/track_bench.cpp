#include "bench/track_bench.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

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
#include "engine/track/tracker.h"

namespace sensable::bench {
namespace {

// Which Table 6.1 row a frame-graph pass belongs to.
std::string rowOf(const std::string& pass) {
  if (pass == "yuv_convert" || pass == "undistort") return "retrieve & undistort";
  if (pass.rfind("gaussian", 0) == 0 || pass == "sobel" || pass.rfind("canny", 0) == 0) return "Canny";
  if (pass.rfind("edge_search", 0) == 0 || pass.rfind("readback_edge_hits", 0) == 0) return "search (all iterations)";
  if (pass.rfind("fit_", 0) == 0) return "fit + next nodes (all iterations)";
  return "other";
}

}  // namespace

int runTrackBench(const TrackBenchOptions& o) {
  if (o.frames < 1) throw InputError("bench track", "--frames", "must be at least 1");
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/stairs_white.json");
  const int stairs = scene.findObject("stairs");
  gpu::ContextOptions context_options;
  context_options.device = o.device;
  gpu::Context context(context_options);
  nlohmann::json json;
  json["device"] = context.deviceInfo().name;
  std::printf("device: %s (%s)\nthe white stairs along the semicircle, %d frames per size, 2 outer iterations\n\n",
              context.deviceInfo().name.c_str(), context.deviceInfo().driver.c_str(), o.frames);
  for (const auto& [w, h] : o.sizes) {
    const geometry::CameraModel camera{w, h, 0.94 * w, 0.94 * w, (w - 1) / 2.0, (h - 1) / 2.0, {}};
    render::Renderer renderer(context, {w, h, render::kRenderColour});
    std::vector<render::Instance> instances;
    for (const auto& obj : scene.objects) instances.push_back({renderer.addModel(scene.models[std::size_t(obj.model)]), obj.world_T_object, obj.id});
    render::TrajectoryOptions traj;
    traj.target = render::sceneTarget(scene);
    const auto samples = render::makeTrajectory(traj);
    std::vector<cv::Mat> frames;
    for (int i = 0; i < o.frames; ++i) {
      const auto& s = samples[std::size_t(i) % samples.size()];
      const auto r = renderer.render(render::PerspectiveView{camera, s.world_T_cam.inverse(), 0.05, 50}, instances);
      cv::Mat gray;
      cv::cvtColor(cv::Mat(h, w, CV_8UC4, const_cast<std::uint8_t*>(r.rgba.data())), gray, cv::COLOR_RGBA2GRAY);
      frames.push_back(gray);
    }
    const auto& obj = scene.objects[std::size_t(stairs)];
    const track::TrackedObject tracked{"stairs", scene.models[std::size_t(obj.model)], samples[0].world_T_cam.inverse() * obj.world_T_object};
    track::TrackerConfig config;
    config.camera = camera;
    // A node spacing that gives about the wanted number of nodes on the first frame.
    {
      track::Tracker probe(context, config, {tracked});
      probe.track({frames[0].data, frames[0].total()}, 0);
      config.nodes.spacing *= std::max(0.2, double(probe.lastNodes().size()) / double(o.target_nodes));
    }
    track::Tracker tracker(context, config, {tracked});
    std::map<std::string, std::vector<double>> rows;
    std::vector<double> wall, nodes;
    int lost = 0;
    for (int i = 0; i < o.frames; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = tracker.track({frames[std::size_t(i)].data, frames[std::size_t(i)].total()}, samples[std::size_t(i) % samples.size()].time);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      lost += r[0].state == track::TrackState::Lost;
      if (i < 3) continue;
      wall.push_back(ms);
      nodes.push_back(double(tracker.lastNodes().size()));
      std::map<std::string, double> frame_rows;
      for (const auto& p : tracker.timings().passes) {
        frame_rows[rowOf(p.name)] += p.gpu_ms > 0 ? p.gpu_ms : p.cpu_ms;
      }
      for (const auto& [row, v] : frame_rows) rows[row].push_back(v);
    }
    std::printf("== %dx%d, %.0f control nodes (spacing %.1f px), %d frames lost ==\n", w, h, median(nodes), config.nodes.spacing, lost);
    std::printf("  %-36s %10s\n", "subtask", "median ms");
    nlohmann::json c;
    c["width"] = w;
    c["height"] = h;
    c["nodes"] = median(nodes);
    c["lost_frames"] = lost;
    for (const char* row : {"retrieve & undistort", "Canny", "search (all iterations)", "fit + next nodes (all iterations)", "other"}) {
      if (!rows.count(row)) continue;
      std::printf("  %-36s %10.3f\n", row, median(rows[row]));
      c["subtask_ms"][row] = median(rows[row]);
    }
    std::printf("  %-36s %10.3f  (predict, nodes, front end, search and fit x2, EKF)\n", "total per frame", median(wall));
    std::printf("  thesis Table 6.1 (2008 GPU, 337 nodes): retrieve & undistort 5.8, Canny 0.7, project & search 12 x 2,\n"
                "  fit 0.7 x 2, Kalman filter 0.1 ms: about 32 ms\n\n");
    c["total_ms"] = median(wall);
    json["cases"].push_back(c);
  }
  writeJson(json, o.json_path);
  return 0;
}

}  // namespace sensable::bench
