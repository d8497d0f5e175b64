#pragma once
// Rendered views of a model for initialisation (thesis §6.8 step A): cameras spread
// over a band of the view sphere around the model, looking at its centre, each view
// keeping its pose, its gray image and its depth, so that matched keypoints can be
// lifted back onto the model (the thesis's gluUnproject).
#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/geometry/camera.h"
#include "engine/init/view_sphere.h"
#include "engine/render/model.h"

namespace sensable::gpu {
class Context;
}
namespace sensable::render {
class Renderer;
}

namespace sensable::init {


// The views' cam_T_obj: a golden-angle spiral over the band, each camera at the
// distance where the bounding sphere fills `fill` of the image. InputError for an
// empty band, no views or an empty model.
std::vector<Eigen::Isometry3d> viewPoses(const render::Bounds& bounds, const geometry::CameraModel& camera, const ViewSphere& sphere);

struct ModelView {
  Eigen::Isometry3d cam_T_obj = Eigen::Isometry3d::Identity();
  int width = 0, height = 0;
  std::vector<std::uint8_t> gray;  // the textured render
  std::vector<float> depth;        // camera-frame z, +infinity off the model
};

// Renders one model alone, textured, on a black background, from any pose.
class ModelViewRenderer {
 public:
  ModelViewRenderer(gpu::Context& context, const render::Model& model, const geometry::CameraModel& camera);
  ~ModelViewRenderer();
  ModelViewRenderer(const ModelViewRenderer&) = delete;
  ModelViewRenderer& operator=(const ModelViewRenderer&) = delete;
  ModelView render(const Eigen::Isometry3d& cam_T_obj);

 private:
  geometry::CameraModel camera_;
  std::unique_ptr<render::Renderer> renderer_;
  int model_ = 0;
};

std::vector<ModelView> renderModelViews(gpu::Context& context, const render::Model& model, const geometry::CameraModel& camera,
                                        const ViewSphere& sphere);

// The model-frame point under `pixel` of a view (nearest pixel), NaN off the model.
Eigen::Vector3d liftToModel(const ModelView& view, const geometry::CameraModel& camera, const Eigen::Vector2f& pixel);

}  // namespace sensable::init
