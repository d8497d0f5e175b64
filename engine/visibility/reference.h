#pragma once
// The CPU reference for visibility queries (visibility.h): one ray per sample, on a
// grid `supersampling` times finer than the query's pixels in each direction, cast
// through a BVH of the target and one of the rest of the scene. Slow and exact up to
// that sampling; the GPU methods are tested against it.
#include <span>
#include <vector>

#include "engine/render/scene.h"
#include "engine/visibility/triangle_bvh.h"
#include "engine/visibility/visibility.h"

namespace sensable::visibility {

class ReferenceVisibility {
 public:
  explicit ReferenceVisibility(const render::Scene& scene);

  // A model the viewpoints may place as ExtraInstance::model; returns its index.
  int addExtraModel(const render::Model& model);

  // Throws InputError for a query that VisibilityQuery::validate refuses. Runs on
  // every core.
  std::vector<ViewVisibility> evaluate(const VisibilityQuery& query, std::span<const Viewpoint> viewpoints,
                                       int supersampling = 4) const;

 private:
  ViewVisibility evaluateOne(const VisibilityQuery& query, const Viewpoint& view, int supersampling) const;
  struct Object {
    TriangleBvh alone;        // its triangles, world frame
    TriangleBvh environment;  // every other object's
  };
  std::vector<Object> objects_;
  std::vector<std::vector<Eigen::Vector3f>> extra_corners_;  // model frame, per extra model
};

}  // namespace sensable::visibility
