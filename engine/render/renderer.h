#pragma once
// Headless raster passes over models placed in a scene: textured and shaded colour,
// object ids and depth from a perspective camera that projects exactly as OpenCV does
// (lens distortion is not applied here), or depth from an orthographic top-down view
// (height maps). Each Renderer owns a compiled frame graph of one size; several
// models, each with several poses, are drawn per frame.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "engine/geometry/camera.h"
#include "engine/graph/resource.h"
#include "engine/render/model.h"

namespace sensable::gpu {
class Context;
}
namespace sensable::graph {
struct FrameTimings;
class FrameGraph;
}

namespace sensable::render {

enum RenderOutput : unsigned {
  kRenderColour = 1u << 0,    // RGBA8
  kRenderDepth = 1u << 1,     // metric, see RenderResult::depth
  kRenderObjectId = 1u << 2,  // uint32, 0 for the background
};

struct RendererConfig {
  int width = 640;
  int height = 480;
  unsigned outputs = kRenderColour | kRenderDepth;
};

// A perspective view: the pinhole part of `camera`; near and far planes in metres.
struct PerspectiveView {
  geometry::CameraModel camera;
  Eigen::Isometry3d cam_T_world = Eigen::Isometry3d::Identity();
  double near_plane = 0.05;
  double far_plane = 50.0;
  // Only this pixel rectangle (x0, y0, x1, y1, half open; clipped to the image) is
  // drawn and read back, through the same projection; the rest of the result is
  // background. All zero: the whole image. The tracker's hidden-line test only needs
  // the pixels around the object, and on CPU devices cost follows the pixel count.
  std::array<int, 4> window{0, 0, 0, 0};
};

// Looking down the world's -z: pixel (col, row) covers x = min_x + (col + 0.5) * cell,
// y = max_y - (row + 0.5) * cell; depth maps to heights in [z_min, z_max].
struct TopDownView {
  double min_x = 0, max_y = 0, cell = 0.01;
  double z_min = -1, z_max = 3;
};

struct Instance {
  int model = 0;  // as returned by Renderer::addModel
  Eigen::Isometry3d world_T_model = Eigen::Isometry3d::Identity();
  std::uint32_t id = 1;  // written to the object-id image
};

struct RenderResult {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;     // when kRenderColour
  std::vector<std::uint32_t> ids;     // when kRenderObjectId
  // When kRenderDepth: perspective views give the camera-frame z of the surface,
  // top-down views its world height; +infinity where nothing was drawn.
  std::vector<float> depth;
  static constexpr float kEmpty = std::numeric_limits<float>::infinity();
};

// What an in-graph depth pass draws, read when the pass is recorded.
struct DepthPassFrame {
  PerspectiveView view;  // its window bounds what is drawn
  std::vector<Instance> instances;
};

class Renderer {
 public:
  Renderer(gpu::Context& context, const RendererConfig& config);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Uploads a model's meshes and textures; returns its index for Instance::model.
  int addModel(const Model& model);

  RenderResult render(const PerspectiveView& view, const std::vector<Instance>& instances);
  RenderResult render(const TopDownView& view, const std::vector<Instance>& instances);
  // Adds a depth-only raster pass to another frame graph (not compiled yet) of this
  // renderer's size, so that later passes there sample the depth without a readback:
  // a D32 image in buffer depth (0 near .. 1 far or nothing drawn), defined inside
  // frame().view.window only. The renderer must have been made with depth as its only
  // output, and must outlive the graph.
  graph::ImageHandle addDepthPass(graph::FrameGraph& graph, const std::string& name, std::function<const DepthPassFrame&()> frame);

  // The OpenCV-convention projection (camera frame to Vulkan clip space).
  static Eigen::Matrix4d clipFromCamera(const geometry::CameraModel& camera, int width, int height, double near_plane,
                                        double far_plane);

  const graph::FrameTimings& timings() const;
  const RendererConfig& config() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// The model-frame point under a pixel of a perspective render (the thesis's
// gluUnproject): the pixel's camera ray at the rendered depth, mapped through the
// instance's pose. NaN when the pixel shows the background.
Eigen::Vector3d unprojectPixel(const PerspectiveView& view, const RenderResult& result, int col, int row,
                               const Eigen::Isometry3d& world_T_model);

}  // namespace sensable::render
