#pragma once
// The GPU visibility engine: answers visibility queries (visibility.h) for a batch of
// candidate viewpoints with one submission and one readback. Vulkan stays behind the
// pimpl so that planners include only this.
//
// Method: rays. For each candidate the host moves the target's triangles into the
// camera frame, keeps the occluders (the rest of the scene and the candidate's extra
// instances) whose projection overlaps the target's inside the image and that come
// nearer than its far side, and lays two grids of about `samples` cells each over the
// target's projection: one over the bounds of its part inside the image (the
// triangles cut to the image, so that a sliver at the border gets all its samples),
// one over the rest of the guard band. One jittered sample per cell; grid lines fall on the image's borders, so
// the in-image split is exact up to the target's outline. The pass
// (visibility_rays.comp) bins the triangles per 8 x 8 tile of cells and casts the
// rays. The grids are as fine for a far target as for a near one, so the fractions'
// error does not grow as the target shrinks and the cost per candidate is fixed: the
// query's resolution scales only target_pixels.
#include <memory>
#include <span>
#include <vector>

#include "engine/visibility/visibility.h"

namespace sensable::gpu {
class Context;
}
namespace sensable::graph {
struct FrameTimings;
}
namespace sensable::render {
struct Model;
struct Scene;
}

namespace sensable::visibility {

struct VisibilityEngineConfig {
  // Per candidate, over the box around the target's projection, for each of the two
  // grids. 4096 keeps both fractions within 0.01 of the dense reference on every one
  // of 3000 random candidates, slivers at the image's border included
  // (tests/test_visibility_engine.cpp).
  int samples = 4096;
};

class VisibilityEngine {
 public:
  VisibilityEngine(gpu::Context& context, const render::Scene& scene, const VisibilityEngineConfig& config = {});
  ~VisibilityEngine();
  VisibilityEngine(const VisibilityEngine&) = delete;
  VisibilityEngine& operator=(const VisibilityEngine&) = delete;

  // A model the viewpoints may place as ExtraInstance::model; returns its index.
  int addExtraModel(const render::Model& model);

  // Evaluates every viewpoint (1 to 4096) in one submission. Throws InputError for a
  // query that VisibilityQuery::validate refuses or an extra model not added.
  std::vector<ViewVisibility> evaluate(const VisibilityQuery& query, std::span<const Viewpoint> viewpoints);

  static constexpr std::size_t kMaxBatch = 4096;

  // The last batch: its pass's GPU time, and how many occluder triangles the host
  // kept per candidate on average.
  const graph::FrameTimings& timings() const;
  double meanOccluders() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sensable::visibility
