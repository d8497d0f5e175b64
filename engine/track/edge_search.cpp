#include "engine/track/edge_search.h"

#include <cmath>
#include <cstring>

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
  std::int32_t padding;  // the shader's ivec4 starts at a 16-byte offset
  std::int32_t roi[4];
};
static_assert(sizeof(SearchPush) == 48);

void validate(const EdgeSearchOptions& o) {
  if (o.cutoff < 1 || o.cutoff > 256) throw InputError("edge search", "cutoff", "must be in [1, 256] pixels");
  if (o.hypotheses < 1 || o.hypotheses > 4) throw InputError("edge search", "hypotheses", "must be in [1, 4]");
  if (!(o.max_angle_deg > 0 && o.max_angle_deg <= 90)) throw InputError("edge search", "max_angle_deg", "must be in (0, 90]");
}

}  // namespace

std::vector<NodeHits> searchEdgesCpu(const EdgeImage& image, std::span<const SearchNode> nodes, const EdgeSearchOptions& o) {
  validate(o);
  const float min_cos = float(std::cos(o.max_angle_deg * M_PI / 180));
  auto edge_at = [&](float x, float y, float nx, float ny) {
    const int qx = int(std::floor(x + 0.5f)), qy = int(std::floor(y + 0.5f));
    const bool whole = image.roi == std::array<int, 4>{0, 0, 0, 0};
    const int x0 = whole ? 0 : image.roi[0], y0 = whole ? 0 : image.roi[1];
    const int x1 = whole ? image.width : image.roi[2], y1 = whole ? image.height : image.roi[3];
    if (qx < x0 || qy < y0 || qx >= x1 || qy >= y1) return false;
    const std::size_t offset = std::size_t(qy) * image.stride + std::size_t(qx);
    if (image.edges[offset] == 0) return false;
    if (!o.check_direction) return true;
    const std::uint32_t g = image.gradient[offset];
    const float gx = float(std::int16_t(g & 0xFFFFu)), gy = float(std::int16_t(g >> 16));
    const float len = std::sqrt(gx * gx + gy * gy);
    return len > 0 && std::abs(gx * nx + gy * ny) >= min_cos * len;
  };
  std::vector<NodeHits> out(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const SearchNode& n = nodes[i];
    NodeHits& h = out[i];
    for (int s = 0; s <= o.cutoff && h.count < o.hypotheses; ++s)
      for (int side = 0; side < 2 && h.count < o.hypotheses; ++side) {
        if (s == 0 && side == 1) break;
        const float d = side == 0 ? float(s) : -float(s);
        if (edge_at(n.x + d * n.nx, n.y + d * n.ny, n.nx, n.ny)) h.distance[std::size_t(h.count++)] = d;
      }
  }
  return out;
}

struct EdgeSearch::Impl {
  gpu::Context& context;
  EdgeSearchOptions options;
  int max_nodes;
  std::unique_ptr<gpu::ComputePipeline> pipeline;
  std::vector<gpu::Buffer> node_buffers, hit_buffers;  // per slot, host visible
  std::vector<int> node_counts;                        // per slot
  int width = 0, height = 0, stride = 0;
  std::array<int, 4> roi{0, 0, 0, 0};  // zero: the whole image
};

EdgeSearch::EdgeSearch(gpu::Context& context, int max_nodes, const EdgeSearchOptions& options, std::uint32_t frames_in_flight)
    : impl_(std::make_unique<Impl>(Impl{context, options, max_nodes, {}, {}, {}, {}})) {
  validate(options);
  if (max_nodes < 1) throw InputError("edge search", "max_nodes", "must be positive");
  gpu::PipelineLayoutDesc layout;
  layout.bindings = {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                     VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
  layout.push_constant_bytes = sizeof(SearchPush);
  const gpu::SpecializationConstant check{0, options.check_direction ? 1u : 0u};
  impl_->pipeline = std::make_unique<gpu::ComputePipeline>(context, "edge_search", gpu::engineShader("edge_search_comp"), layout,
                                                           std::span(&check, 1));
  for (std::uint32_t s = 0; s < frames_in_flight; ++s) {
    impl_->node_buffers.emplace_back(context, VkDeviceSize(max_nodes) * 16, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
                                     gpu::MemoryUsage::HostUpload);
    impl_->hit_buffers.emplace_back(context, VkDeviceSize(max_nodes) * 16, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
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

graph::BufferHandle EdgeSearch::addTo(graph::FrameGraph& g, graph::BufferHandle nodes, graph::BufferHandle edges,
                                      graph::BufferHandle gradient, int width, int height, int stride) {
  Impl& m = *impl_;
  if (m.options.check_direction && !gradient.valid())
    throw InputError("edge search", "gradient", "the direction test needs the front end's gradient output");
  m.width = width, m.height = height, m.stride = stride;
  std::vector<gpu::Buffer*> hit_ptrs;
  for (auto& b : m.hit_buffers) hit_ptrs.push_back(&b);
  graph::ImportOptions host_read;
  host_read.host_reads_after_frame = true;
  const graph::BufferHandle host_hits = g.importBuffer("host_edge_hits", hit_ptrs, host_read);
  struct Search {
    graph::BufferHandle hits;
  };
  const graph::BufferHandle hits =
      g.addPass<Search>(
           "edge_search", graph::PassKind::Compute,
           [&](graph::PassBuilder& b, Search& d) {
             b.read(edges, graph::Access::SampledRead);
             if (gradient.valid()) b.read(gradient, graph::Access::SampledRead);
             b.read(nodes, graph::Access::SampledRead);
             d.hits = b.write(b.createBuffer("edge_hits", {VkDeviceSize(m.max_nodes) * 16}), graph::Access::StorageWrite);
           },
           [this, edges, gradient, nodes](const Search& d, graph::PassContext& ctx) {
             Impl& im = *impl_;
             const int count = im.node_counts[ctx.slot()];
             if (count == 0) return;
             const VkBufferView edge_view = ctx.texelView(edges, VK_FORMAT_R8_UINT);
             const VkDescriptorSet set = ctx.descriptors().allocate(im.pipeline->setLayout());
             gpu::DescriptorWriter()
                 .texelBuffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, edge_view)
                 .texelBuffer(1, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                              gradient.valid() ? ctx.texelView(gradient, VK_FORMAT_R32_UINT) : edge_view)
                 .texelBuffer(2, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, ctx.texelView(nodes, VK_FORMAT_R32G32B32A32_SFLOAT))
                 .buffer(3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ctx.buffer(d.hits))
                 .update(ctx.device(), set);
             const bool whole = im.roi == std::array<int, 4>{0, 0, 0, 0};
             const SearchPush push{im.width, im.height, im.stride, count, im.options.cutoff, im.options.hypotheses,
                                   float(std::cos(im.options.max_angle_deg * M_PI / 180)), 0,
                                   {whole ? 0 : im.roi[0], whole ? 0 : im.roi[1], whole ? im.width : im.roi[2],
                                    whole ? im.height : im.roi[3]}};
             im.pipeline->bind(ctx.cmd());
             im.pipeline->bindSet(ctx.cmd(), set);
             im.pipeline->pushConstants(ctx.cmd(), push);
             vkCmdDispatch(ctx.cmd(), std::uint32_t((count + 63) / 64), 1, 1);
           })
          .hits;
  struct Copy {
    graph::BufferHandle out;
  };
  return g.addPass<Copy>(
      "readback_edge_hits", graph::PassKind::Transfer,
      [&](graph::PassBuilder& b, Copy& d) {
        b.read(hits, graph::Access::TransferRead);
        d.out = b.write(host_hits, graph::Access::TransferWrite);
      },
      [this, hits](const Copy& d, graph::PassContext& ctx) {
        const int count = impl_->node_counts[ctx.slot()];
        if (count == 0) return;
        const VkBufferCopy region{0, 0, VkDeviceSize(count) * 16};
        vkCmdCopyBuffer(ctx.cmd(), ctx.buffer(hits), ctx.buffer(d.out), 1, &region);
      }).out;
}

void EdgeSearch::setNodes(std::uint32_t slot, std::span<const SearchNode> nodes) {
  Impl& m = *impl_;
  if (slot >= m.node_buffers.size()) throw Error("edge search: no frame slot " + std::to_string(slot));
  if (nodes.size() > std::size_t(m.max_nodes))
    throw InputError("edge search", "nodes", std::to_string(nodes.size()) + " exceed the " + std::to_string(m.max_nodes) + " reserved");
  for (const SearchNode& n : nodes)
    if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.nx) || !std::isfinite(n.ny))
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
      if (std::isnan(d)) break;
      out[i].distance[std::size_t(k)] = d;
      out[i].count = k + 1;
    }
  return out;
}

void EdgeSearch::setRoi(int x0, int y0, int x1, int y1) { impl_->roi = {x0, y0, x1, y1}; }

const EdgeSearchOptions& EdgeSearch::options() const { return impl_->options; }

}  // namespace sensable::track
