#include "engine/init/model_views.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/error.h"
#include "engine/render/renderer.h"
#include "engine/render/trajectory.h"

namespace sensable::init {

std::vector<Eigen::Isometry3d> viewPoses(const render::Bounds& bounds, const geometry::CameraModel& camera, const ViewSphere& s) {
  if (bounds.empty) throw InputError("model views", "model", "is empty");
  if (s.views < 1) throw InputError("model views", "views", "must be at least 1");
  if (!(s.max_elevation_deg >= s.min_elevation_deg) || !(s.max_azimuth_deg >= s.min_azimuth_deg) || s.min_elevation_deg < -90 ||
      s.max_elevation_deg > 90)
    throw InputError("model views", "elevation, azimuth", "need min <= max and elevations within [-90, 90]");
  if (!(s.fill > 0 && s.fill <= 1)) throw InputError("model views", "fill", "must be in (0, 1]");
  const Eigen::Vector3d centre = (0.5 * (bounds.min + bounds.max)).cast<double>();
  const double radius = std::max(1e-6, 0.5 * double(bounds.size().norm()));
  // The bounding sphere spans `fill` of the smaller image side.
  const double half_side = 0.5 * std::min(camera.width / camera.fx, camera.height / camera.fy);
  const double distance = radius / std::sin(std::atan(s.fill * half_side));
  const double golden = M_PI * (3 - std::sqrt(5.0));
  const double sin_lo = std::sin(s.min_elevation_deg * M_PI / 180), sin_hi = std::sin(s.max_elevation_deg * M_PI / 180);
  const double az_lo = s.min_azimuth_deg * M_PI / 180, az_range = (s.max_azimuth_deg - s.min_azimuth_deg) * M_PI / 180;
  std::vector<Eigen::Isometry3d> out;
  for (int k = 0; k < s.views; ++k) {
    // Equal areas of the band per view: uniform in sin(elevation), azimuth by golden angle.
    const double elevation = std::asin(sin_lo + (sin_hi - sin_lo) * (k + 0.5) / s.views);
    const double azimuth = az_lo + std::fmod(k * golden, 2 * M_PI) / (2 * M_PI) * az_range;
    const Eigen::Vector3d eye =
        centre + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    out.push_back(render::lookAt(eye, centre).inverse());  // lookAt gives obj_T_cam: the model frame is the world
  }
  return out;
}

ModelViewRenderer::ModelViewRenderer(gpu::Context& context, const render::Model& model, const geometry::CameraModel& camera)
    : camera_(camera),
      renderer_(std::make_unique<render::Renderer>(context, render::RendererConfig{camera.width, camera.height,
                                                                                    render::kRenderColour | render::kRenderDepth})),
      model_(renderer_->addModel(model)) {}

ModelViewRenderer::~ModelViewRenderer() = default;

ModelView ModelViewRenderer::render(const Eigen::Isometry3d& cam_T_obj) {
  const render::PerspectiveView view{camera_, cam_T_obj, 0.01, 100};
  const render::RenderResult r = renderer_->render(view, {{model_, Eigen::Isometry3d::Identity(), 1}});
  ModelView v;
  v.cam_T_obj = cam_T_obj, v.width = r.width, v.height = r.height, v.depth = r.depth;
  v.gray.resize(std::size_t(r.width) * std::size_t(r.height));
  for (std::size_t i = 0; i < v.gray.size(); ++i)  // BT.601 luma, as the front end
    v.gray[i] = std::uint8_t(std::lround(0.299 * r.rgba[4 * i] + 0.587 * r.rgba[4 * i + 1] + 0.114 * r.rgba[4 * i + 2]));
  return v;
}

std::vector<ModelView> renderModelViews(gpu::Context& context, const render::Model& model, const geometry::CameraModel& camera,
                                        const ViewSphere& sphere) {
  ModelViewRenderer renderer(context, model, camera);
  std::vector<ModelView> views;
  for (const Eigen::Isometry3d& pose : viewPoses(model.bounds(), camera, sphere)) views.push_back(renderer.render(pose));
  return views;
}

Eigen::Vector3d liftToModel(const ModelView& view, const geometry::CameraModel& camera, const Eigen::Vector2f& pixel) {
  const int col = int(std::lround(pixel.x())), row = int(std::lround(pixel.y()));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (col < 0 || row < 0 || col >= view.width || row >= view.height) return {nan, nan, nan};
  const float z = view.depth[std::size_t(row) * std::size_t(view.width) + std::size_t(col)];
  if (!std::isfinite(z)) return {nan, nan, nan};
  // The camera ray through the pixel's centre at the rendered depth, into the model frame.
  const Eigen::Vector3d p((col - camera.cx) / camera.fx * z, (row - camera.cy) / camera.fy * z, z);
  return view.cam_T_obj.inverse() * p;
}

}  // namespace sensable::init
