#include "engine/perception/overhead_segmenter.h"

#include <cstring>
#include <string>

#include "engine/core/error.h"
#include "engine/gpu/context.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/shader_registry.h"
#include "engine/graph/frame_graph.h"
#include "engine/graph/storage_binding.h"
#include "engine/perception/morphology_pipeline.h"

namespace sensable::perception {
namespace {

struct SegmentPush {
  std::uint32_t low[8], high[8];  // Y | U << 8 | V << 16 per class
  std::int32_t words, classes;
};
static_assert(sizeof(SegmentPush) == 72);

constexpr VkDescriptorType kStorage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;

std::uint32_t packBounds(const std::array<std::uint8_t, 3>& b) { return b[0] | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16; }

}  // namespace

struct OverheadSegmenter::Impl {
  gpu::Context& context;
  SegmenterConfig config;
  SegmentPush segment_push{};
  std::unique_ptr<gpu::ComputePipeline> segment;
  // Morphology steps in order, each a pipeline specialised for its operation and radius.
  std::vector<std::unique_ptr<gpu::ComputePipeline>> steps;
  gpu::Buffer frame, ping, pong, result;
  std::unique_ptr<graph::FrameGraph> graph;

  Impl(gpu::Context& ctx, SegmenterConfig cfg) : context(ctx), config(std::move(cfg)) {
    const SegmenterConfig& c = config;
    if (c.width <= 0 || c.height <= 0 || c.width % 4 != 0)
      throw InputError("overhead segmenter", "size", std::to_string(c.width) + "x" + std::to_string(c.height) +
                                                         ": the width must be a positive multiple of 4");
    if (c.classes.empty() || c.classes.size() > std::size_t(kMaxColourClasses))
      throw InputError("overhead segmenter", "classes", "needs 1 to 8 colour classes");
    for (const int r : {c.open_radius, c.close_radius})
      if (r < 0 || r > 4) throw InputError("overhead segmenter", "open_radius, close_radius", "must be in [0, 4]");
    for (std::size_t k = 0; k < c.classes.size(); ++k)
      segment_push.low[k] = packBounds(c.classes[k].low), segment_push.high[k] = packBounds(c.classes[k].high);
    segment_push.words = c.width * c.height / 4;
    segment_push.classes = int(c.classes.size());

    const gpu::PipelineLayoutDesc two_buffers_segment{{kStorage, kStorage}, sizeof(SegmentPush)};
    segment = std::make_unique<gpu::ComputePipeline>(ctx, "overhead_segment_comp", gpu::engineShader("overhead_segment_comp"),
                                                     two_buffers_segment);
    auto morph = [&](const char* name, int radius, bool dilate) { steps.push_back(makeMorphologyPipeline(ctx, name, radius, dilate)); };
    if (c.open_radius > 0) morph("overhead_open_erode", c.open_radius, false), morph("overhead_open_dilate", c.open_radius, true);
    if (c.close_radius > 0) morph("overhead_close_dilate", c.close_radius, true), morph("overhead_close_erode", c.close_radius, false);

    const VkDeviceSize pixels = VkDeviceSize(c.width) * VkDeviceSize(c.height);
    frame = gpu::Buffer(ctx, pixels * 2, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::HostUpload);
    ping = gpu::Buffer(ctx, pixels, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::DeviceLocal);
    pong = gpu::Buffer(ctx, pixels, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::DeviceLocal);
    result = gpu::Buffer(ctx, pixels, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::HostReadback);
    buildGraph();
  }

  std::uint32_t groups() const { return std::uint32_t((config.width * config.height / 4 + 63) / 64); }

  void buildGraph() {
    graph = std::make_unique<graph::FrameGraph>(context, 1);
    graph::FrameGraph& g = *graph;
    graph::ImportOptions host_read;
    host_read.host_reads_after_frame = true;
    const graph::BufferHandle in = g.importBuffer("overhead_frame", {&frame});
    graph::BufferHandle buffers[2] = {g.importBuffer("overhead_mask_a", {&ping}), g.importBuffer("overhead_mask_b", {&pong})};
    const graph::BufferHandle out = g.importBuffer("overhead_masks", {&result}, host_read);
    // Each step reads the previous one's buffer and writes the next; the last writes
    // the host-visible result.
    struct Step {
      graph::BufferHandle from, to;
    };
    graph::BufferHandle current = in;
    const std::size_t count = steps.size() + 1;
    for (std::size_t i = 0; i < count; ++i) {
      const bool last = i + 1 == count;
      const graph::BufferHandle target = last ? out : buffers[i % 2];
      const gpu::ComputePipeline& pipe = i == 0 ? *segment : *steps[i - 1];
      const Step& step = g.addPass<Step>(
          i == 0 ? "overhead_segment" : pipe.name(), graph::PassKind::Compute,
          [&](graph::PassBuilder& b, Step& d) {
            d.from = b.read(current, graph::Access::StorageRead);
            d.to = b.write(target, graph::Access::StorageWrite);
            if (last) b.sideEffect();
          },
          [this, &pipe, first = i == 0](const Step& d, graph::PassContext& ctx) {
            graph::bindStorageBuffers(ctx, pipe, {d.from, d.to});
            if (first) {
              pipe.pushConstants(ctx.cmd(), segment_push);
            } else {
              const MorphologyPush p{config.width, config.height};
              pipe.pushConstants(ctx.cmd(), p);
            }
            vkCmdDispatch(ctx.cmd(), groups(), 1, 1);
          });
      current = step.to;
      if (!last) buffers[i % 2] = step.to;
    }
    g.compile();
  }
};

OverheadSegmenter::OverheadSegmenter(gpu::Context& context, SegmenterConfig config)
    : impl_(std::make_unique<Impl>(context, std::move(config))) {}
OverheadSegmenter::~OverheadSegmenter() = default;

MaskView OverheadSegmenter::segment(std::span<const std::uint8_t> uyvy) {
  Impl& m = *impl_;
  const std::size_t expected = std::size_t(m.config.width) * std::size_t(m.config.height) * 2;
  if (uyvy.size() != expected)
    throw InputError("overhead segmenter", "frame", "expected " + std::to_string(expected) + " bytes (" +
                                                        std::to_string(m.config.width) + "x" + std::to_string(m.config.height) +
                                                        " UYVY), got " + std::to_string(uyvy.size()));
  m.graph->beginFrame();
  std::memcpy(m.frame.mapped(), uyvy.data(), uyvy.size());
  m.graph->execute();
  m.graph->wait();
  return {m.result.mapped(), m.config.width, m.config.height, std::size_t(m.config.width)};
}

const graph::FrameTimings& OverheadSegmenter::timings() const { return impl_->graph->timings(); }
void OverheadSegmenter::setGpuTimestamps(bool enabled) { impl_->graph->setGpuTimestamps(enabled); }
const SegmenterConfig& OverheadSegmenter::config() const { return impl_->config; }

}  // namespace sensable::perception
