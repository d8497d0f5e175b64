#include "engine/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/core/error.h"
#include "engine/geometry/projection.h"
#include "engine/gpu/context.h"
#include "engine/gpu/descriptors.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/shader_registry.h"
#include "engine/gpu/transfer.h"
#include "engine/graph/frame_graph.h"

namespace sensable::render {
namespace {

using graph::Access;
using graph::BufferHandle;
using graph::ImageHandle;
using graph::PassKind;

constexpr VkFormat kColourFormat = VK_FORMAT_R8G8B8A8_UNORM;
constexpr VkFormat kIdFormat = VK_FORMAT_R32_UINT;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
constexpr float kAmbient = 0.35f;

struct DrawPush {
  float clip_from_model[16];  // column-major
  float light[4];
  float base_color[4];
  std::uint32_t info[4];
};
static_assert(sizeof(DrawPush) == 112);

// Interleaved position, normal, uv: what mesh.vert reads.
struct Vertex {
  float position[3], normal[3], uv[2];
};

struct GpuMesh {
  gpu::Buffer vertices, indices;
  std::uint32_t index_count = 0;
  Eigen::Affine3f model_from_node;
  Eigen::Vector4f base_color{1, 1, 1, 1};
  int texture = -1;  // index into Impl::textures
};

// A depth-buffer value of a perspective render as camera-frame z.
double cameraZ(const PerspectiveView& view, float buffer_depth) {
  if (!(buffer_depth < 1.0f)) return RenderResult::kEmpty;
  const double n = view.near_plane, f = view.far_plane;
  return f * n / (f - double(buffer_depth) * (f - n));
}

}  // namespace

struct Renderer::Impl {
  Impl(gpu::Context& ctx, const RendererConfig& cfg);
  void buildGraph();
  // Draws and reads back `area`: raw depth (0..1) inside it, background outside it
  // (the clear colour, id 0, depth RenderResult::kEmpty).
  RenderResult run(const Eigen::Matrix4d& clip_from_world, const Eigen::Vector3d& light_world,
                   const std::vector<Instance>& instances, const VkRect2D& area);
  VkRect2D wholeImage() const { return {{0, 0}, {std::uint32_t(config.width), std::uint32_t(config.height)}}; }
  struct Perspective;
  Perspective perspective(const PerspectiveView& view) const;
  void record(graph::PassContext& ctx, ImageHandle colour, ImageHandle ids, ImageHandle depth);

  gpu::Context& context;
  RendererConfig config;
  bool depth_only;
  std::vector<std::vector<GpuMesh>> models;
  std::vector<gpu::Image> textures;
  gpu::Image white;  // bound when a mesh has no texture
  gpu::Sampler sampler;
  std::unique_ptr<gpu::GraphicsPipeline> pipeline;
  gpu::Buffer host_colour, host_ids, host_depth;
  std::unique_ptr<graph::FrameGraph> graph;
  // The frame being recorded.
  Eigen::Matrix4d clip_from_world = Eigen::Matrix4d::Identity();
  Eigen::Vector3d light_world = Eigen::Vector3d::UnitZ();
  const std::vector<Instance>* instances = nullptr;
  VkRect2D area{};
};

Renderer::Impl::Impl(gpu::Context& ctx, const RendererConfig& cfg)
    : context(ctx),
      config(cfg),
      depth_only((cfg.outputs & (kRenderColour | kRenderObjectId)) == 0),
      white(ctx, {1, 1, kColourFormat, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT}),
      sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_REPEAT) {
  if (cfg.width <= 0 || cfg.height <= 0 || cfg.width > 16384 || cfg.height > 16384)
    throw InputError("renderer", "width/height", "must be in [1, 16384], got " + std::to_string(cfg.width) + "x" +
                                                     std::to_string(cfg.height));
  if ((cfg.outputs & (kRenderColour | kRenderObjectId | kRenderDepth)) == 0)
    throw InputError("renderer", "outputs", "asks for no image");
  const std::uint8_t one[4] = {255, 255, 255, 255};
  gpu::uploadImage(ctx, white, one, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);

  gpu::GraphicsPipelineDesc desc;
  desc.vertex_spirv = gpu::engineShader("mesh_vert");
  if (!depth_only) {
    desc.fragment_spirv = gpu::engineShader("mesh_frag");
    desc.color_formats = {kColourFormat, kIdFormat};
  }
  desc.layout.bindings = {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER};
  desc.layout.push_constant_bytes = sizeof(DrawPush);
  desc.depth_format = kDepthFormat;
  desc.vertex_stride = sizeof(Vertex);
  desc.attributes = {{0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
                     {1, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)},
                     {2, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv)}};
  pipeline = std::make_unique<gpu::GraphicsPipeline>(ctx, depth_only ? "mesh_depth" : "mesh", desc);

  const VkDeviceSize pixels = VkDeviceSize(cfg.width) * VkDeviceSize(cfg.height);
  auto host = [&](VkDeviceSize bytes) {
    return gpu::Buffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryUsage::HostReadback);
  };
  if (cfg.outputs & kRenderColour) host_colour = host(pixels * 4);
  if (cfg.outputs & kRenderObjectId) host_ids = host(pixels * 4);
  if (cfg.outputs & kRenderDepth) host_depth = host(pixels * 4);
  buildGraph();
}

void Renderer::Impl::buildGraph() {
  graph = std::make_unique<graph::FrameGraph>(context, 1);
  graph::FrameGraph& g = *graph;
  const auto w = std::uint32_t(config.width), h = std::uint32_t(config.height);
  struct Targets {
    ImageHandle colour, ids, depth;
  };
  const Targets& t = g.addPass<Targets>(
      "raster", PassKind::Graphics,
      [&](graph::PassBuilder& b, Targets& d) {
        if (!depth_only) {
          d.colour = b.write(b.createImage("colour", {w, h, kColourFormat}), Access::ColorAttachment);
          d.ids = b.write(b.createImage("object_ids", {w, h, kIdFormat}), Access::ColorAttachment);
        }
        d.depth = b.write(b.createImage("depth", {w, h, kDepthFormat}), Access::DepthAttachment);
      },
      [this](const Targets& d, graph::PassContext& ctx) { record(ctx, d.colour, d.ids, d.depth); });
  graph::ImportOptions host_read;
  host_read.host_reads_after_frame = true;
  auto read_back = [&](const char* name, ImageHandle image, gpu::Buffer& target, VkImageAspectFlags aspect) {
    struct Copy {
      BufferHandle out;
    };
    const BufferHandle host = g.importBuffer(std::string("host_") + name, {&target}, host_read);
    g.addPass<Copy>(
        std::string("readback_") + name, PassKind::Transfer,
        [&](graph::PassBuilder& b, Copy& d) {
          b.read(image, Access::TransferRead);
          d.out = b.write(host, Access::TransferWrite);
        },
        [this, image, aspect, w](const Copy& d, graph::PassContext& ctx) {
          VkBufferImageCopy region{};
          region.bufferOffset = (VkDeviceSize(area.offset.y) * w + VkDeviceSize(area.offset.x)) * 4;  // every output has 4-byte texels
          region.bufferRowLength = w;
          region.imageSubresource = {aspect, 0, 0, 1};
          region.imageOffset = {area.offset.x, area.offset.y, 0};
          region.imageExtent = {area.extent.width, area.extent.height, 1};
          vkCmdCopyImageToBuffer(ctx.cmd(), ctx.image(image), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, ctx.buffer(d.out), 1,
                                 &region);
        });
  };
  if (config.outputs & kRenderColour) read_back("colour", t.colour, host_colour, VK_IMAGE_ASPECT_COLOR_BIT);
  if (config.outputs & kRenderObjectId) read_back("object_ids", t.ids, host_ids, VK_IMAGE_ASPECT_COLOR_BIT);
  if (config.outputs & kRenderDepth) read_back("depth", t.depth, host_depth, VK_IMAGE_ASPECT_DEPTH_BIT);
  g.compile();
}

void Renderer::Impl::record(graph::PassContext& ctx, ImageHandle colour, ImageHandle ids, ImageHandle depth) {
  VkCommandBuffer cmd = ctx.cmd();
  VkRenderingAttachmentInfo colour_targets[2]{};
  for (int i = 0; i < 2; ++i) {
    colour_targets[i].sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO;
    colour_targets[i].imageView = depth_only ? VK_NULL_HANDLE : ctx.view(i == 0 ? colour : ids);
    colour_targets[i].imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    colour_targets[i].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    colour_targets[i].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  }
  colour_targets[0].clearValue.color = {{0, 0, 0, 1}};
  colour_targets[1].clearValue.color.uint32[0] = 0;
  VkRenderingAttachmentInfo depth_target{};
  depth_target.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO;
  depth_target.imageView = ctx.view(depth);
  depth_target.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  depth_target.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  depth_target.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  depth_target.clearValue.depthStencil = {1.0f, 0};
  const auto w = std::uint32_t(config.width), h = std::uint32_t(config.height);
  VkRenderingInfo info{};
  info.sType = VK_STRUCTURE_TYPE_RENDERING_INFO;
  info.renderArea = area;  // also bounds the clears
  info.layerCount = 1;
  info.colorAttachmentCount = depth_only ? 0 : 2;
  info.pColorAttachments = colour_targets;
  info.pDepthAttachment = &depth_target;
  vkCmdBeginRendering(cmd, &info);
  const VkViewport viewport{0, 0, float(w), float(h), 0, 1};  // the whole image: the projection does not change
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &area);
  pipeline->bind(cmd);
  for (const Instance& instance : *instances) {
    for (const GpuMesh& mesh : models[std::size_t(instance.model)]) {
      const Eigen::Affine3d world_from_node = instance.world_T_model * mesh.model_from_node.cast<double>();
      const Eigen::Matrix4f clip = (clip_from_world * world_from_node.matrix()).cast<float>();
      const Eigen::Vector3f light = (world_from_node.linear().inverse() * light_world).normalized().cast<float>();
      DrawPush push{};
      std::memcpy(push.clip_from_model, clip.data(), sizeof push.clip_from_model);
      push.light[0] = light.x(), push.light[1] = light.y(), push.light[2] = light.z(), push.light[3] = kAmbient;
      for (int i = 0; i < 4; ++i) push.base_color[i] = mesh.base_color[i];
      push.info[0] = instance.id;
      push.info[1] = mesh.texture >= 0 ? 1u : 0u;
      const gpu::Image& texture = mesh.texture >= 0 ? textures[std::size_t(mesh.texture)] : white;
      const VkDescriptorSet set = ctx.descriptors().allocate(pipeline->setLayout());
      gpu::DescriptorWriter()
          .image(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, texture.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                 sampler.handle())
          .update(ctx.device(), set);
      pipeline->bindSet(cmd, set);
      pipeline->pushConstants(cmd, push);
      const VkBuffer vb = mesh.vertices.handle();
      const VkDeviceSize zero = 0;
      vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &zero);
      vkCmdBindIndexBuffer(cmd, mesh.indices.handle(), 0, VK_INDEX_TYPE_UINT32);
      vkCmdDrawIndexed(cmd, mesh.index_count, 1, 0, 0, 0);
    }
  }
  vkCmdEndRendering(cmd);
}

RenderResult Renderer::Impl::run(const Eigen::Matrix4d& clip, const Eigen::Vector3d& light,
                                 const std::vector<Instance>& list, const VkRect2D& rect) {
  for (const Instance& i : list)
    if (i.model < 0 || std::size_t(i.model) >= models.size())
      throw InputError("renderer", "instance.model", "no model " + std::to_string(i.model) + " was added");
  clip_from_world = clip;
  light_world = light;
  instances = &list;
  area = rect;
  graph->beginFrame();
  graph->execute();
  graph->wait();
  instances = nullptr;
  RenderResult r;
  r.width = config.width;
  r.height = config.height;
  const std::size_t n = std::size_t(config.width) * std::size_t(config.height);
  const bool whole = rect.extent.width == std::uint32_t(config.width) && rect.extent.height == std::uint32_t(config.height);
  // The area's rows from a host buffer (four bytes per texel); every other texel is `background`.
  auto copy = [&](void* out, const std::uint8_t* host, std::uint32_t background) {
    auto* bytes = static_cast<std::uint8_t*>(out);
    if (whole) {
      std::memcpy(bytes, host, n * 4);
      return;
    }
    for (std::size_t i = 0; i < n; ++i) std::memcpy(bytes + 4 * i, &background, 4);
    for (std::uint32_t y = 0; y < rect.extent.height; ++y) {
      const std::size_t first = (std::size_t(rect.offset.y) + y) * std::size_t(config.width) + std::size_t(rect.offset.x);
      std::memcpy(bytes + 4 * first, host + 4 * first, std::size_t(rect.extent.width) * 4);
    }
  };
  if (config.outputs & kRenderColour) {
    r.rgba.resize(n * 4);
    copy(r.rgba.data(), host_colour.mapped(), 0xFF000000u);  // opaque black (little endian), the clear colour
  }
  if (config.outputs & kRenderObjectId) {
    r.ids.resize(n);
    copy(r.ids.data(), host_ids.mapped(), 0u);
  }
  if (config.outputs & kRenderDepth) {
    r.depth.resize(n);
    std::uint32_t empty_bits;
    const float empty = RenderResult::kEmpty;
    std::memcpy(&empty_bits, &empty, 4);
    copy(r.depth.data(), host_depth.mapped(), empty_bits);
  }
  return r;
}

Renderer::Renderer(gpu::Context& context, const RendererConfig& config) : impl_(std::make_unique<Impl>(context, config)) {}
Renderer::~Renderer() = default;

int Renderer::addModel(const Model& model) {
  Impl& m = *impl_;
  const int texture_base = int(m.textures.size());
  for (const Texture& t : model.textures) {
    if (t.width <= 0 || t.height <= 0 || t.rgba.size() != std::size_t(t.width) * std::size_t(t.height) * 4)
      throw InputError(model.source, "texture '" + t.name + "'", "has no or inconsistent pixel data");
    gpu::Image image(m.context, {std::uint32_t(t.width), std::uint32_t(t.height), kColourFormat,
                                 VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT});
    gpu::uploadImage(m.context, image, t.rgba, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    m.textures.push_back(std::move(image));
  }
  std::vector<GpuMesh> parts;
  for (std::size_t n = 0; n < model.nodes.size(); ++n)
    for (int mi : model.nodes[n].meshes) {
      const Mesh& mesh = model.meshes[std::size_t(mi)];
      if (mesh.indices.empty()) continue;
      // Flat normals (one copy of each corner per triangle) where the mesh has none.
      std::vector<Vertex> vertices;
      std::vector<std::uint32_t> indices;
      const bool flat = mesh.normals.size() != mesh.positions.size();
      for (const std::uint32_t v : mesh.indices)
        if (v >= mesh.positions.size()) throw InputError(model.source, "mesh '" + mesh.name + "'", "index out of range");
      if (flat) {
        for (std::size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
          const Eigen::Vector3f& a = mesh.positions[mesh.indices[k]];
          const Eigen::Vector3f normal =
              (mesh.positions[mesh.indices[k + 1]] - a).cross(mesh.positions[mesh.indices[k + 2]] - a).normalized();
          for (int c = 0; c < 3; ++c) {
            const std::uint32_t v = mesh.indices[k + std::size_t(c)];
            Vertex out{};
            std::memcpy(out.position, mesh.positions[v].data(), 12);
            std::memcpy(out.normal, normal.data(), 12);
            if (v < mesh.uvs.size()) std::memcpy(out.uv, mesh.uvs[v].data(), 8);
            indices.push_back(std::uint32_t(vertices.size()));
            vertices.push_back(out);
          }
        }
      } else {
        for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
          Vertex out{};
          std::memcpy(out.position, mesh.positions[v].data(), 12);
          std::memcpy(out.normal, mesh.normals[v].data(), 12);
          if (v < mesh.uvs.size()) std::memcpy(out.uv, mesh.uvs[v].data(), 8);
          vertices.push_back(out);
        }
        indices = mesh.indices;
      }
      GpuMesh g;
      g.vertices = gpu::Buffer(m.context, vertices.size() * sizeof(Vertex),
                               VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryUsage::DeviceLocal);
      gpu::uploadBuffer(m.context, g.vertices,
                        {reinterpret_cast<const std::uint8_t*>(vertices.data()), vertices.size() * sizeof(Vertex)});
      g.indices = gpu::Buffer(m.context, indices.size() * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                              gpu::MemoryUsage::DeviceLocal);
      gpu::uploadBuffer(m.context, g.indices, {reinterpret_cast<const std::uint8_t*>(indices.data()), indices.size() * 4});
      g.index_count = std::uint32_t(indices.size());
      g.model_from_node = model.modelFromNode(int(n));
      if (mesh.material >= 0) {
        if (std::size_t(mesh.material) >= model.materials.size())
          throw InputError(model.source, "mesh '" + mesh.name + "'", "names a material that does not exist");
        const Material& mat = model.materials[std::size_t(mesh.material)];
        g.base_color = mat.base_color;
        if (mat.texture >= 0) g.texture = texture_base + mat.texture;
      }
      parts.push_back(std::move(g));
    }
  m.models.push_back(std::move(parts));
  return int(m.models.size() - 1);
}

Eigen::Matrix4d Renderer::clipFromCamera(const geometry::CameraModel& c, int width, int height, double n, double f) {
  // OpenCV puts pixel centres at integer coordinates; Vulkan's framebuffer has them at
  // +0.5, with y down like OpenCV's camera frame, so no flip is needed.
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 2 * c.fx / width;
  p(0, 2) = 2 * (c.cx + 0.5) / width - 1;
  p(1, 1) = 2 * c.fy / height;
  p(1, 2) = 2 * (c.cy + 0.5) / height - 1;
  p(2, 2) = f / (f - n);
  p(2, 3) = -f * n / (f - n);
  p(3, 2) = 1;
  return p;
}

// The checks and projection every perspective render starts from.
struct Renderer::Impl::Perspective {
  Eigen::Matrix4d clip_from_world;
  Eigen::Vector3d towards_camera;  // a headlight: light comes from the camera
  VkRect2D area;
};

Renderer::Impl::Perspective Renderer::Impl::perspective(const PerspectiveView& view) const {
  view.camera.validate("renderer camera");
  if (!(view.near_plane > 0) || !(view.far_plane > view.near_plane))
    throw InputError("renderer", "near/far", "need 0 < near < far");
  Perspective p;
  p.clip_from_world =
      clipFromCamera(view.camera, config.width, config.height, view.near_plane, view.far_plane) * view.cam_T_world.matrix();
  p.towards_camera = view.cam_T_world.inverse().linear() * Eigen::Vector3d(0, 0, -1);
  p.area = wholeImage();
  if (view.window != std::array<int, 4>{0, 0, 0, 0}) {
    const int x0 = std::clamp(view.window[0], 0, config.width), y0 = std::clamp(view.window[1], 0, config.height);
    const int x1 = std::clamp(view.window[2], x0, config.width), y1 = std::clamp(view.window[3], y0, config.height);
    if (x1 == x0 || y1 == y0) throw InputError("renderer", "window", "is empty inside the image");
    p.area = {{x0, y0}, {std::uint32_t(x1 - x0), std::uint32_t(y1 - y0)}};
  }
  return p;
}

RenderResult Renderer::render(const PerspectiveView& view, const std::vector<Instance>& instances) {
  Impl& m = *impl_;
  const Impl::Perspective p = m.perspective(view);
  const VkRect2D& area = p.area;
  RenderResult r = m.run(p.clip_from_world, p.towards_camera, instances, area);
  for (std::uint32_t y = 0; !r.depth.empty() && y < area.extent.height; ++y) {
    float* row = r.depth.data() + (std::size_t(area.offset.y) + y) * std::size_t(r.width) + std::size_t(area.offset.x);
    for (std::uint32_t x = 0; x < area.extent.width; ++x) row[x] = float(cameraZ(view, row[x]));
  }
  return r;
}

RenderResult Renderer::render(const TopDownView& view, const std::vector<Instance>& instances) {
  Impl& m = *impl_;
  if (!(view.cell > 0) || !(view.z_max > view.z_min)) throw InputError("renderer", "top-down view", "needs cell > 0 and z_max > z_min");
  const double w = m.config.width * view.cell, h = m.config.height * view.cell;
  Eigen::Matrix4d clip = Eigen::Matrix4d::Zero();
  clip(0, 0) = 2 / w;
  clip(0, 3) = -2 * view.min_x / w - 1;
  clip(1, 1) = -2 / h;
  clip(1, 3) = 2 * view.max_y / h - 1;
  clip(2, 2) = -1 / (view.z_max - view.z_min);
  clip(2, 3) = view.z_max / (view.z_max - view.z_min);
  clip(3, 3) = 1;
  RenderResult r = m.run(clip, Eigen::Vector3d::UnitZ(), instances, m.wholeImage());
  for (float& d : r.depth) d = d >= 1.0f ? RenderResult::kEmpty : float(view.z_max - double(d) * (view.z_max - view.z_min));
  return r;
}

graph::ImageHandle Renderer::addDepthPass(graph::FrameGraph& g, const std::string& name, std::function<const DepthPassFrame&()> frame) {
  Impl& m = *impl_;
  if (!m.depth_only) throw Error("renderer: addDepthPass needs a renderer whose only output is depth");
  struct Target {
    ImageHandle depth;
  };
  const auto w = std::uint32_t(m.config.width), h = std::uint32_t(m.config.height);
  return g.addPass<Target>(
              name, PassKind::Graphics,
              [&](graph::PassBuilder& b, Target& d) { d.depth = b.write(b.createImage(name, {w, h, kDepthFormat}), Access::DepthAttachment); },
              [this, frame = std::move(frame)](const Target& d, graph::PassContext& ctx) {
                Impl& im = *impl_;
                const DepthPassFrame& f = frame();
                for (const Instance& i : f.instances)
                  if (i.model < 0 || std::size_t(i.model) >= im.models.size())
                    throw InputError("renderer", "instance.model", "no model " + std::to_string(i.model) + " was added");
                const Impl::Perspective p = im.perspective(f.view);
                im.clip_from_world = p.clip_from_world;
                im.light_world = p.towards_camera;
                im.instances = &f.instances;
                im.area = p.area;
                im.record(ctx, {}, {}, d.depth);
                im.instances = nullptr;
              })
      .depth;
}

const graph::FrameTimings& Renderer::timings() const { return impl_->graph->timings(); }
const RendererConfig& Renderer::config() const { return impl_->config; }

Eigen::Vector3d unprojectPixel(const PerspectiveView& view, const RenderResult& result, int col, int row,
                               const Eigen::Isometry3d& world_T_model) {
  if (result.depth.empty()) throw Error("unprojectPixel: the render has no depth");
  if (col < 0 || row < 0 || col >= result.width || row >= result.height) throw Error("unprojectPixel: pixel outside the image");
  const float z = result.depth[std::size_t(row) * std::size_t(result.width) + std::size_t(col)];
  if (!std::isfinite(z)) return Eigen::Vector3d::Constant(std::nan(""));
  const Eigen::Vector3d in_camera = geometry::unprojectPinhole(view.camera, {double(col), double(row)}, double(z));
  return (view.cam_T_world * world_T_model).inverse() * in_camera;
}

}  // namespace sensable::render
