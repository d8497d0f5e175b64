#include "engine/track/edge_search.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "engine/core/error.h"
#include "engine/gpu/context.h"
#include "engine/gpu/descriptors.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/shader_registry.h"
#include "engine/graph/frame_graph.h"

namespace sensable::track {
namespace {

struct SearchPush {
  std::int32_t width, height, stride, node_count, cutoff, k;
  float min_cos;
  std::int32_t edge_words;
  std::int32_t roi[4];
  std::int32_t window[4];
  float near_plane, far_plane, tolerance;
  std::int32_t hidden_line;  // the test on
  float intrinsics[4];
  std::int32_t triangle_count, padding[3];
};
static_assert(sizeof(SearchPush) == 112);

// The hidden-line test's window, resolved against the image (zero: the whole image).
std::array<int, 4> windowOf(const HiddenLineTest& t, int width, int height) {
  return t.window == std::array<int, 4>{0, 0, 0, 0} ? std::array<int, 4>{0, 0, width, height} : t.window;
}

void validate(const EdgeSearchOptions& o) {
  if (o.cutoff < 1 || o.cutoff > 256) throw InputError("edge search", "cutoff", "must be in [1, 256] pixels");
  if (o.hypotheses < 1 || o.hypotheses > 4) throw InputError("edge search", "hypotheses", "must be in [1, 4]");
  if (!(o.max_angle_deg > 0 && o.max_angle_deg <= 90)) throw InputError("edge search", "max_angle_deg", "must be in (0, 90]");
}

// The pixels a ray enters, in order: edge_search.comp's Walk, float for float.
struct PixelWalk {
  static constexpr float kNever = 1e30f;
  int x, y, step_x, step_y;
  float next_x, next_y, delta_x, delta_y;
  PixelWalk(float px, float py, float dx, float dy, int qx, int qy)
      : x(qx), y(qy), step_x(dx > 0 ? 1 : -1), step_y(dy > 0 ? 1 : -1),
        next_x(dx != 0 ? (float(qx) + 0.5f * float(step_x) - px) / dx : kNever),
        next_y(dy != 0 ? (float(qy) + 0.5f * float(step_y) - py) / dy : kNever),
        delta_x(dx != 0 ? 1.0f / std::abs(dx) : kNever),
        delta_y(dy != 0 ? 1.0f / std::abs(dy) : kNever) {}
  float advance() {
    if (next_x <= next_y) {
      x += step_x;
      return std::exchange(next_x, next_x + delta_x);
    }
    y += step_y;
    return std::exchange(next_y, next_y + delta_y);
  }
};

}  // namespace

std::uint16_t packMagnitudeSector(int dx, int dy) {
  constexpr int kShift = 15, kTan22 = 13573;  // round(tan(22.5°) 2^15), as cv::Canny
  const int ax = std::abs(dx), ay = std::abs(dy) << kShift;
  const int tan22x = ax * kTan22, tan67x = tan22x + (ax << (kShift + 1));
  const int sector = ay < tan22x ? 0 : (ay > tan67x ? 1 : ((dx ^ dy) < 0 ? 3 : 2));
  return std::uint16_t(std::min(std::abs(dx) + std::abs(dy), 0x3FFF) | (sector << 14));
}

std::vector<std::uint32_t> packEdgeBits(const std::uint8_t* edges, int width, int height, std::size_t stride, std::size_t words_per_row) {
  if (words_per_row * 32 < std::size_t(width)) throw InputError("edge bits", "words_per_row", "too few for the image width");
  std::vector<std::uint32_t> bits(words_per_row * std::size_t(height), 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (edges[std::size_t(y) * stride + std::size_t(x)]) bits[std::size_t(y) * words_per_row + std::size_t(x) / 32] |= 1u << (x % 32);
  return bits;
}

std::vector<NodeHits> searchEdgesCpu(const EdgeImage& image, std::span<const SearchNode> nodes, const EdgeSearchOptions& o) {
  validate(o);
  if (o.subpixel && !image.magnitude) throw InputError("edge search", "magnitude", "the sub-pixel step needs the magnitude image");
  if (o.check_direction && !image.gradient) throw InputError("edge search", "gradient", "the direction test needs the gradient image");
  const float min_cos = float(std::cos(o.max_angle_deg * M_PI / 180));
  const bool whole = image.roi == std::array<int, 4>{0, 0, 0, 0};
  const int x0 = whole ? 0 : image.roi[0], y0 = whole ? 0 : image.roi[1];
  const int x1 = whole ? image.width : image.roi[2], y1 = whole ? image.height : image.roi[3];
  auto offset_of = [&](int x, int y) { return std::size_t(y) * image.stride + std::size_t(x); };
  auto edge_at = [&](int qx, int qy, float nx, float ny) {
    if (qx < x0 || qy < y0 || qx >= x1 || qy >= y1) return false;
    const std::size_t offset = offset_of(qx, qy);
    if (((image.edges[std::size_t(qy) * image.edge_words + std::size_t(qx) / 32] >> (qx % 32)) & 1u) == 0) return false;
    if (!o.check_direction) return true;
    const std::uint32_t g = image.gradient[offset];
    const float gx = float(std::int16_t(g & 0xFFFFu)), gy = float(std::int16_t(g >> 16));
    const float len = std::sqrt(gx * gx + gy * gy);
    return len > 0 && std::abs(gx * nx + gy * ny) >= min_cos * len;
  };
  auto magnitude_at = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= image.width || y >= image.height) return 0.0f;
    return float(image.magnitude[offset_of(x, y)] & 0x3FFFu);
  };
  auto distance_to = [&](int qx, int qy, const SearchNode& n) {
    float ex = float(qx), ey = float(qy);
    if (o.subpixel) {
      static constexpr int kStep[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
      const int* u = kStep[image.magnitude[offset_of(qx, qy)] >> 14];
      const float before = magnitude_at(qx - u[0], qy - u[1]), at = magnitude_at(qx, qy), after = magnitude_at(qx + u[0], qy + u[1]);
      const float curvature = before - 2.0f * at + after;
      if (curvature < 0) {
        const float t = std::clamp(0.5f * (before - after) / curvature, -0.5f, 0.5f);
        ex += t * float(u[0]), ey += t * float(u[1]);
      }
    }
    return (ex - n.x) * n.nx + (ey - n.y) * n.ny;
  };
  const std::array<int, 4> window = windowOf(image.hidden_line, image.width, image.height);
  const HiddenLineTest& hl = image.hidden_line;
  const float fx = float(hl.intrinsics[0]), fy = float(hl.intrinsics[1]), cx = float(hl.intrinsics[2]), cy = float(hl.intrinsics[3]);
  // edge_search_raycast.comp's nearestSurface(), float for float.
  auto nearest_surface = [&](float sx, float sy) {
    const Eigen::Vector3f dir((sx - cx) / fx, (sy - cy) / fy, 1.0f);
    float nearest = 1e30f;
    for (const OccluderTriangle& t : image.occluders) {
      const Eigen::Vector3f a(t.a[0], t.a[1], t.a[2]);
      const Eigen::Vector3f e1 = Eigen::Vector3f(t.b[0], t.b[1], t.b[2]) - a, e2 = Eigen::Vector3f(t.c[0], t.c[1], t.c[2]) - a;
      const Eigen::Vector3f h = dir.cross(e2);
      const float det = e1.dot(h);
      if (std::abs(det) < 1e-20f) continue;
      const float inv = 1.0f / det;
      const Eigen::Vector3f from_a = -a;
      const float u = from_a.dot(h) * inv;
      if (u < 0.0f || u > 1.0f) continue;
      const Eigen::Vector3f q = from_a.cross(e1);
      const float v = dir.dot(q) * inv;
      if (v < 0.0f || u + v > 1.0f) continue;
      const float depth = e2.dot(q) * inv;
      if (depth > 0.0f) nearest = std::min(nearest, depth);
    }
    return nearest;
  };
  auto visible = [&](const SearchNode& n) {  // the shaders' visible(), float for float
    if (!hl.enabled) return true;
    if (!image.occluders.empty()) {
      for (const float side : {0.0f, 1.0f, -1.0f}) {
        const float surface = nearest_surface(n.x + side * n.nx, n.y + side * n.ny);
        if (surface >= 1e30f || n.z <= surface * (1.0f + float(hl.tolerance)) + 1e-3f) return true;
      }
      return false;
    }
    if (!image.depth) return true;
    for (const float side : {0.0f, 1.0f, -1.0f}) {
      const int qx = std::clamp(int(std::floor(n.x + side * n.nx + 0.5f)), 0, image.width - 1);
      const int qy = std::clamp(int(std::floor(n.y + side * n.ny + 0.5f)), 0, image.height - 1);
      if (qx < window[0] || qy < window[1] || qx >= window[2] || qy >= window[3]) return true;
      const float d = image.depth[std::size_t(qy) * std::size_t(image.width) + std::size_t(qx)];
      if (d >= 1.0f) return true;
      const float f = float(hl.far_plane), near = float(hl.near_plane);
      const float surface = f * near / (f - d * (f - near));
      if (n.z <= surface * (1.0f + float(hl.tolerance)) + 1e-3f) return true;
    }
    return false;
  };
  std::vector<NodeHits> out(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const SearchNode& n = nodes[i];
    NodeHits& h = out[i];
    if (!visible(n)) {
      h.hidden = true;
      continue;
    }
    const int qx = int(std::floor(n.x + 0.5f)), qy = int(std::floor(n.y + 0.5f));
    if (edge_at(qx, qy, n.nx, n.ny)) h.distance[std::size_t(h.count++)] = distance_to(qx, qy, n);
    PixelWalk ahead(n.x, n.y, n.nx, n.ny, qx, qy), behind(n.x, n.y, -n.nx, -n.ny, qx, qy);
    float t_ahead = ahead.advance(), t_behind = behind.advance();
    while (h.count < o.hypotheses) {
      const bool forward = t_ahead <= t_behind;
      if ((forward ? t_ahead : t_behind) > float(o.cutoff)) break;
      const PixelWalk& w = forward ? ahead : behind;
      if (edge_at(w.x, w.y, n.nx, n.ny)) h.distance[std::size_t(h.count++)] = distance_to(w.x, w.y, n);
      if (forward) t_ahead = ahead.advance();
      else t_behind = behind.advance();
    }
  }
  return out;
}

struct EdgeSearch::Impl {
  Impl(gpu::Context& c, const EdgeSearchOptions& o, int max)
      : context(c), options(o), max_nodes(max), nearest(c, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE) {}
  gpu::Context& context;
  EdgeSearchOptions options;
  int max_nodes;
  std::unique_ptr<gpu::ComputePipeline> pipeline;
  std::vector<gpu::Buffer> node_buffers, hit_buffers;  // per slot, host visible
  std::vector<int> node_counts;                        // per slot
  int width = 0, height = 0, stride = 0, edge_words = 0;
  int max_occluders = 0;                          // > 0: the ray-cast variant
  std::vector<gpu::Buffer> occluder_buffers;      // per slot, host visible
  std::vector<int> occluder_counts;               // per slot
  std::array<int, 4> roi{0, 0, 0, 0};  // zero: the whole image
  HiddenLineTest hidden_line;
  gpu::Sampler nearest;  // for the depth image
};

EdgeSearch::EdgeSearch(gpu::Context& context, int max_nodes, const EdgeSearchOptions& options, std::uint32_t frames_in_flight,
                       int max_occluders)
    : impl_(std::make_unique<Impl>(context, options, max_nodes)) {
  validate(options);
  if (max_nodes < 1) throw InputError("edge search", "max_nodes", "must be positive");
  if (max_occluders < 0) throw InputError("edge search", "max_occluders", "must not be negative");
  const bool rays = max_occluders > 0;
  impl_->max_occluders = max_occluders;
  gpu::PipelineLayoutDesc layout;
  layout.bindings = {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                     VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                     VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                     rays ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER : VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER};
  layout.push_constant_bytes = sizeof(SearchPush);
  const std::array<gpu::SpecializationConstant, 2> constants{
      {{0, options.check_direction ? 1u : 0u}, {1, options.subpixel ? 1u : 0u}}};
  impl_->pipeline = std::make_unique<gpu::ComputePipeline>(
      context, "edge_search", gpu::engineShader(rays ? "edge_search_raycast_comp" : "edge_search_comp"), layout, constants);
  for (std::uint32_t s = 0; s < frames_in_flight && rays; ++s)
    impl_->occluder_buffers.emplace_back(context, VkDeviceSize(max_occluders) * sizeof(OccluderTriangle),
                                         VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, gpu::MemoryUsage::HostUpload);
  impl_->occluder_counts.assign(frames_in_flight, 0);
  for (std::uint32_t s = 0; s < frames_in_flight; ++s) {
    impl_->node_buffers.emplace_back(context, VkDeviceSize(max_nodes) * sizeof(SearchNode), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
                                     gpu::MemoryUsage::HostUpload);
    impl_->hit_buffers.emplace_back(context, VkDeviceSize(max_nodes) * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                    gpu::MemoryUsage::HostReadback);
  }
  impl_->node_counts.assign(frames_in_flight, 0);
}

EdgeSearch::~EdgeSearch() = default;

graph::BufferHandle EdgeSearch::importNodes(graph::FrameGraph& g) {
  std::vector<gpu::Buffer*> node_ptrs;
  for (auto& b : impl_->node_buffers) node_ptrs.push_back(&b);
  return g.importBuffer("control_nodes", node_ptrs);
}

graph::BufferHandle EdgeSearch::addTo(graph::FrameGraph& g, graph::BufferHandle nodes, const Inputs& in) {
  Impl& m = *impl_;
  if (m.options.check_direction && !in.gradient.valid())
    throw InputError("edge search", "gradient", "the direction test needs the front end's gradient output");
  if (m.options.subpixel && !in.magnitude.valid())
    throw InputError("edge search", "magnitude", "the sub-pixel step needs the front end's magnitude image");
  const bool rays = m.max_occluders > 0;
  if (!rays && !in.depth.valid()) throw InputError("edge search", "depth", "the hidden-line test needs a depth render of the objects");
  graph::BufferHandle occluders;
  if (rays) {
    std::vector<gpu::Buffer*> ptrs;
    for (auto& b : m.occluder_buffers) ptrs.push_back(&b);
    occluders = g.importBuffer("occluder_triangles", ptrs);
  }
  if (in.edge_words * 32 < in.width) throw InputError("edge search", "edge_words", "the edge bit plane is narrower than the image");
  m.width = in.width, m.height = in.height, m.stride = in.stride, m.edge_words = in.edge_words;
  std::vector<gpu::Buffer*> hit_ptrs;
  for (auto& b : m.hit_buffers) hit_ptrs.push_back(&b);
  graph::ImportOptions host_read;
  host_read.host_reads_after_frame = true;
  const graph::BufferHandle host_hits = g.importBuffer("host_edge_hits", hit_ptrs, host_read);
  struct Search {
    graph::BufferHandle hits;
  };
  return g.addPass<Search>(
           "edge_search", graph::PassKind::Compute,
           [&](graph::PassBuilder& b, Search& d) {
             b.read(in.edges, graph::Access::SampledRead);
             if (in.gradient.valid()) b.read(in.gradient, graph::Access::SampledRead);
             if (in.magnitude.valid()) b.read(in.magnitude, graph::Access::SampledRead);
             if (rays) b.read(occluders, graph::Access::SampledRead);
             else b.read(in.depth, graph::Access::SampledRead);
             b.read(nodes, graph::Access::SampledRead);
             // Straight into host-visible memory: a few kilobytes, not worth a copy pass.
             d.hits = b.write(host_hits, graph::Access::StorageWrite);
           },
           [this, in, nodes, occluders](const Search& d, graph::PassContext& ctx) {
             Impl& im = *impl_;
             const int count = im.node_counts[ctx.slot()];
             if (count == 0) return;
             // Unused inputs are bound to the edge bits: the shader's constants never read them.
             const VkBufferView edge_view = ctx.texelView(in.edges, VK_FORMAT_R32_UINT);
             const VkDescriptorSet set = ctx.descriptors().allocate(im.pipeline->setLayout());
             gpu::DescriptorWriter writer;
             if (occluders.valid()) writer.texelBuffer(5, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                                                       ctx.texelView(occluders, VK_FORMAT_R32G32B32A32_SFLOAT));
             else writer.image(5, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, ctx.view(in.depth), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                               im.nearest.handle());
             writer
                 .texelBuffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, edge_view)
                 .texelBuffer(1, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                              in.gradient.valid() ? ctx.texelView(in.gradient, VK_FORMAT_R32_UINT) : edge_view)
                 .texelBuffer(2, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, ctx.texelView(nodes, VK_FORMAT_R32G32B32A32_SFLOAT))
                 .buffer(3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ctx.buffer(d.hits))
                 .texelBuffer(4, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                              in.magnitude.valid() ? ctx.texelView(in.magnitude, VK_FORMAT_R16_UINT)
                                                   : ctx.texelView(in.edges, VK_FORMAT_R16_UINT))
                 .update(ctx.device(), set);
             const bool whole = im.roi == std::array<int, 4>{0, 0, 0, 0};
             const std::array<int, 4> window = windowOf(im.hidden_line, im.width, im.height);
             const SearchPush push{im.width, im.height, im.stride, count, im.options.cutoff, im.options.hypotheses,
                                   float(std::cos(im.options.max_angle_deg * M_PI / 180)), im.edge_words,
                                   {whole ? 0 : im.roi[0], whole ? 0 : im.roi[1], whole ? im.width : im.roi[2],
                                    whole ? im.height : im.roi[3]},
                                   {window[0], window[1], window[2], window[3]},
                                   float(im.hidden_line.near_plane), float(im.hidden_line.far_plane),
                                   float(im.hidden_line.tolerance), im.hidden_line.enabled ? 1 : 0,
                                   {float(im.hidden_line.intrinsics[0]), float(im.hidden_line.intrinsics[1]),
                                    float(im.hidden_line.intrinsics[2]), float(im.hidden_line.intrinsics[3])},
                                   im.occluder_counts[ctx.slot()], {0, 0, 0}};
             im.pipeline->bind(ctx.cmd());
             im.pipeline->bindSet(ctx.cmd(), set);
             im.pipeline->pushConstants(ctx.cmd(), push);
             vkCmdDispatch(ctx.cmd(), std::uint32_t((count + 63) / 64), 1, 1);
           })
      .hits;
}

void EdgeSearch::setNodes(std::uint32_t slot, std::span<const SearchNode> nodes) {
  Impl& m = *impl_;
  if (slot >= m.node_buffers.size()) throw Error("edge search: no frame slot " + std::to_string(slot));
  if (nodes.size() > std::size_t(m.max_nodes))
    throw InputError("edge search", "nodes", std::to_string(nodes.size()) + " exceed the " + std::to_string(m.max_nodes) + " reserved");
  for (const SearchNode& n : nodes)
    if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.nx) || !std::isfinite(n.ny) || !std::isfinite(n.z))
      throw InputError("edge search", "nodes", "a node position or normal is not finite");
  std::memcpy(m.node_buffers[slot].mapped(), nodes.data(), nodes.size() * sizeof(SearchNode));
  m.node_counts[slot] = int(nodes.size());
}

std::vector<NodeHits> EdgeSearch::hits(std::uint32_t slot) const {
  const Impl& m = *impl_;
  std::vector<NodeHits> out(std::size_t(m.node_counts.at(slot)));
  const auto* raw = reinterpret_cast<const float*>(m.hit_buffers[slot].mapped());
  for (std::size_t i = 0; i < out.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      const float d = raw[4 * i + std::size_t(k)];
      if (std::isinf(d) && d < 0) {  // the shader's mark of a hidden node
        out[i].hidden = true;
        break;
      }
      if (std::isnan(d)) break;
      out[i].distance[std::size_t(k)] = d;
      out[i].count = k + 1;
    }
  return out;
}

void EdgeSearch::setRoi(int x0, int y0, int x1, int y1) { impl_->roi = {x0, y0, x1, y1}; }

void EdgeSearch::setHiddenLine(const HiddenLineTest& test) {
  if (!(test.near_plane > 0) || !(test.far_plane > test.near_plane) || !(test.tolerance >= 0))
    throw InputError("edge search", "hidden-line test", "needs 0 < near < far and a tolerance >= 0");
  if (impl_->max_occluders > 0 && test.enabled && !(test.intrinsics[0] > 0 && test.intrinsics[1] > 0))
    throw InputError("edge search", "hidden-line test", "casting rays needs the focal lengths fx, fy > 0");
  impl_->hidden_line = test;
}

void EdgeSearch::setOccluders(std::uint32_t slot, std::span<const OccluderTriangle> triangles) {
  Impl& m = *impl_;
  if (m.max_occluders == 0) throw Error("edge search: setOccluders on a search that reads a depth render");
  if (slot >= m.occluder_buffers.size()) throw Error("edge search: no frame slot " + std::to_string(slot));
  if (triangles.size() > std::size_t(m.max_occluders))
    throw InputError("edge search", "occluders",
                     std::to_string(triangles.size()) + " triangles exceed the " + std::to_string(m.max_occluders) + " reserved");
  for (const OccluderTriangle& t : triangles)
    for (const auto* corner : {&t.a, &t.b, &t.c})
      if (!std::isfinite((*corner)[0]) || !std::isfinite((*corner)[1]) || !std::isfinite((*corner)[2]))
        throw InputError("edge search", "occluders", "a triangle corner is not finite");
  std::memcpy(m.occluder_buffers[slot].mapped(), triangles.data(), triangles.size() * sizeof(OccluderTriangle));
  m.occluder_counts[slot] = int(triangles.size());
}

const EdgeSearchOptions& EdgeSearch::options() const { return impl_->options; }

}  // namespace sensable::track
