#include "bench/visibility_bench.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include "bench/bench_util.h"
#include "bench/visibility_cases.h"
#include "engine/core/error.h"
#include "engine/gpu/context.h"
#include "engine/graph/frame_graph.h"
#include "engine/render/renderer.h"
#include "engine/render/scene.h"
#include "engine/visibility/predicted_covariance.h"
#include "engine/visibility/reference.h"
#include "engine/visibility/visibility_engine.h"

namespace sensable::bench {
namespace {

std::string scenePath(const std::string& file) {
  return file.find('/') == std::string::npos ? std::string(SENSABLE_SCENES_DIR) + "/" + file : file;
}

struct CaseResult {
  double wall_ms = 0, gpu_ms = 0;  // medians for the batch
  double max_abs_error = 0;        // over both fractions, on the checked candidates
  double occluders = 0;
  double nodes = 0;  // visible control nodes per candidate, with covariance
  std::vector<visibility::ViewVisibility> fractions;
};

// The measures a case times: the fractions alone, or the fractions and the predicted
// covariance, as a planner asks for them.
enum class Measure { Occlusion, Covariance };

CaseResult runCase(visibility::VisibilityEngine& engine, const visibility::CovariancePredictor& predictor,
                   const visibility::VisibilityQuery& query, const std::vector<visibility::Viewpoint>& views, Measure measure,
                   const VisibilityBenchOptions& o) {
  std::vector<double> wall, gpu;
  CaseResult r;
  std::vector<visibility::PredictedCovariance> covariance;
  for (int run = -1; run < o.runs; ++run) {  // run -1 warms allocations and the pipeline
    const auto start = std::chrono::steady_clock::now();
    r.fractions = engine.evaluate(query, views);
    if (measure == Measure::Covariance) covariance = predictor.evaluate(query, views);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (run < 0) continue;
    wall.push_back(ms);
    gpu.push_back(engine.timings().passes.empty() ? 0 : engine.timings().passes.front().gpu_ms);
  }
  r.wall_ms = median(wall);
  r.gpu_ms = median(gpu);
  r.occluders = engine.meanOccluders();
  for (const visibility::PredictedCovariance& c : covariance) r.nodes += c.visible_nodes / double(views.size());
  return r;
}

// The largest difference from the reference over both fractions, on the first `checked`
// candidates whose target shows 1 % of the image or more.
double maxError(const visibility::ReferenceVisibility& reference, const visibility::VisibilityQuery& query,
                const std::vector<visibility::Viewpoint>& views, const std::vector<visibility::ViewVisibility>& result, int checked) {
  const std::size_t count = std::min<std::size_t>(views.size(), std::size_t(checked));
  const std::vector<visibility::ViewVisibility> truth = reference.evaluate(query, std::span(views).first(count));
  double error = 0;
  for (std::size_t i = 0; i < count; ++i)
    if (truth[i].target_pixels >= 0.01 * query.width * query.height)
      error = std::max({error, std::abs(result[i].unoccluded - truth[i].unoccluded), std::abs(result[i].in_image - truth[i].in_image)});
  return error;
}

// The raster method's floor: one object-id pass of the whole scene per candidate at the
// query's size, read back, as a planner would submit it. Counting by fragments needs
// two such passes (the target alone, and with the rest), so twice this bounds the
// method from below; an atlas would save submissions, not pixels.
double rasterPassMs(gpu::Context& context, const render::Scene& scene, const visibility::VisibilityQuery& query,
                    const std::vector<visibility::Viewpoint>& views, int runs) {
  render::Renderer renderer(context, {query.width, query.height, render::kRenderObjectId});
  std::vector<render::Instance> instances;
  for (const render::SceneObject& object : scene.objects)
    instances.push_back({renderer.addModel(scene.models[std::size_t(object.model)]), object.world_T_object, object.id});
  std::vector<double> ms;
  const std::size_t count = std::min<std::size_t>(views.size(), 32);
  const geometry::CameraModel camera = query.scaledCamera();
  for (int run = -1; run < runs; ++run) {
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < count; ++i)
      renderer.render(render::PerspectiveView{camera, views[i].cam_T_world, query.near_plane, query.far_plane}, instances);
    if (run >= 0) ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / double(count));
  }
  return median(ms);
}

}  // namespace

int runVisibilityBench(const VisibilityBenchOptions& o) {
  if (o.runs < 1) throw InputError("bench visibility", "--runs", "must be at least 1");
  for (const int batch : o.batches)
    if (batch < 1 || std::size_t(batch) > visibility::VisibilityEngine::kMaxBatch)
      throw InputError("bench visibility", "--batches", std::to_string(batch) + ": expected 1 to 4096 candidates");
  gpu::ContextOptions context_options;
  context_options.device = o.device;
  gpu::Context context(context_options);
  const auto& device = context.deviceInfo();
  std::printf("%s\nvisibility by rays: occlusion and in-image fractions, medians of %d timed runs per case, "
              "errors against the dense reference (4 samples per pixel side) on up to %d candidates a case "
              "whose target shows 1 %% of the image or more\n",
              machineLine(device.name, device.driver).c_str(), o.runs, o.checked);
  std::printf("thesis (§7.6, §8.5): one occlusion query per configuration, 0.6-2 ms each\n");
  std::printf("covariance rows: the fractions, then the predicted pose covariance of the tracker's nodes at 640x480 "
              "(CPU, every core), for the same candidates\n");
  nlohmann::json json;
  json["machine"] = machineJson(device.name, device.driver);
  json["thesis_ms_per_configuration"] = {0.6, 2.0};
  json["cases"] = nlohmann::json::array();
  json["methods"] = nlohmann::json::array();
  visibility::VisibilityEngineConfig config;
  if (o.samples > 0) config.samples = o.samples;
  for (const auto& [file, target_name] : o.scenes) {
    const render::Scene scene = render::loadScene(scenePath(file));
    const int target = scene.findObject(target_name);
    if (target < 0) throw InputError(file, "target", "no object named '" + target_name + "' in the scene");
    visibility::VisibilityEngine engine(context, scene, config);
    visibility::ReferenceVisibility reference(scene);
    visibility::CovariancePredictor predictor(scene);
    ViewpointCases cases;
    cases.arm_model = engine.addExtraModel(armModel());
    reference.addExtraModel(armModel());
    predictor.addExtraModel(armModel());
    const int most = *std::max_element(o.batches.begin(), o.batches.end());
    const std::vector<visibility::Viewpoint> all = randomViewpoints(scene, target, most, cases);
    std::size_t triangles = 0;
    for (const render::Model& model : scene.models) triangles += model.triangleCount();
    std::printf("\n== %s, target %s (%zu triangles in the scene), %d cells per grid ==\n", file.c_str(), target_name.c_str(), triangles,
                config.samples);
    std::printf("  %-10s %-9s %6s %14s %14s %12s %11s %7s %12s\n", "measure", "size", "batch", "ms/candidate", "GPU ms/cand.", "batch ms",
                "occluders", "nodes", "max |error|");
    std::map<std::string, double> errors;
    for (const auto& [width, height] : o.sizes) {
      visibility::VisibilityQuery query;
      query.camera = visibilityCamera();
      query.width = width;
      query.height = height;
      query.target = target;
      const double raster = rasterPassMs(context, scene, query, all, o.runs);
      const std::string size_text = std::to_string(width) + "x" + std::to_string(height);
      std::printf("  raster     %-9s  one object-id pass and readback per candidate: %.4f ms; fragment counting needs two, %.4f ms\n",
                  size_text.c_str(), raster, 2 * raster);
      json["cases"].push_back({{"scene", file}, {"target", target_name}, {"resolution", size_text}, {"batch", 1},
                               {"measure", "raster_pass"}, {"ms_per_pass", raster}, {"ms_per_candidate_at_least", 2 * raster}});
      double rays = INFINITY;  // the occlusion rows' best amortised time
      for (const Measure measure : {Measure::Occlusion, Measure::Covariance})
        for (const int batch : o.batches) {
          const std::vector<visibility::Viewpoint> views(all.begin(), all.begin() + batch);
          CaseResult r = runCase(engine, predictor, query, views, measure, o);
          // The fractions do not depend on the measure: one comparison serves both rows.
          const std::string key = std::to_string(width) + "x" + std::to_string(height) + "/" + std::to_string(batch);
          if (measure == Measure::Occlusion) errors[key] = maxError(reference, query, views, r.fractions, o.checked);
          r.max_abs_error = errors[key];
          if (measure == Measure::Occlusion) rays = std::min(rays, r.wall_ms / batch);
          const std::string size = std::to_string(width) + "x" + std::to_string(height);
          const char* name = measure == Measure::Occlusion ? "occlusion" : "covariance";
          std::printf("  %-10s %-9s %6d %14.4f %14.4f %12.3f %11.1f %7.1f %12.4f\n", name, size.c_str(), batch, r.wall_ms / batch,
                      r.gpu_ms / batch, r.wall_ms, r.occluders, r.nodes, r.max_abs_error);
          json["cases"].push_back({{"scene", file},
                                   {"target", target_name},
                                   {"resolution", size},
                                   {"batch", batch},
                                   {"measure", name},
                                   {"ms_per_candidate", r.wall_ms / batch},
                                   {"gpu_ms_per_candidate", r.gpu_ms / batch},
                                   {"max_abs_error", r.max_abs_error},
                                   {"mean_occluders", r.occluders},
                                   {"mean_visible_nodes", r.nodes}});
        }
      // The method for this scene and size, by these measurements (the engine has rays only
      // while they win: the raster floor alone is many times their cost).
      std::printf("  method     %-9s  %s: rays %.4f ms per candidate against raster at least %.4f (%.0fx)\n", size_text.c_str(),
                  rays <= 2 * raster ? "rays" : "raster would win", rays, 2 * raster, 2 * raster / rays);
      json["methods"].push_back({{"scene", file}, {"resolution", size_text}, {"rays_ms", rays}, {"raster_at_least_ms", 2 * raster},
                                 {"chosen", rays <= 2 * raster ? "rays" : "raster"}});
    }
  }
  writeJson(json, o.json_path);
  return 0;
}

}  // namespace sensable::bench
