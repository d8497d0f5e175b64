// The front end's frame graph: one compute pass per stage, transfer passes for the
// requested readbacks. Execute callbacks read the per-frame parameters and rectangles.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/core/error.h"
#include "engine/gpu/context.h"
#include "engine/gpu/descriptors.h"
#include "engine/image/frontend_impl.h"

namespace sensable::image {
namespace {

using graph::Access;
using graph::BufferHandle;
using graph::PassKind;

struct ImagePush {
  std::int32_t rect[4];
  std::int32_t width, height, stride;
};
struct RemapPush {
  ImagePush image;
  std::int32_t frac_bits;
};
struct GaussPush {
  ImagePush image;
  std::int32_t radius;
  std::uint32_t weights[13];
};
struct NmsPush {
  ImagePush image;
  std::int32_t plane_words, low, high;
};
struct EdgesPush {
  ImagePush image;
  std::int32_t plane_words;
};
struct SweepPush {
  std::int32_t rect[4];
  std::int32_t plane_words, round_index, height, round_count;
  std::uint32_t round_groups;
};
// Data of a pass with one output buffer.
struct Single {
  BufferHandle out;
};

static_assert(sizeof(ImagePush) == 28 && sizeof(GaussPush) == 84 && sizeof(NmsPush) == 40);

Rect grow(const Rect& r, int dx, int dy, int width, int height) {
  return {std::max(r.x0 - dx, 0), std::max(r.y0 - dy, 0), std::min(r.x1 + dx, width), std::min(r.y1 + dy, height)};
}

// Aligned in x to `n` pixels: passes produce 16 (8-bit images) or 32 (bit planes)
// pixels per invocation.
Rect alignWords(Rect r, int n) {
  if (r.empty()) return {0, 0, 0, 0};
  r.x0 = r.x0 / n * n;
  r.x1 = (r.x1 + n - 1) / n * n;
  return r;
}

std::uint32_t groups(int n, int per_group) { return static_cast<std::uint32_t>((n + per_group - 1) / per_group); }

// Rows per invocation of sobel, canny_nms (their ROWS constants) and gaussian_columns.
constexpr int kSobelRows = 4;
constexpr int kNmsRows = 4;
constexpr int kColumnRows = 4;

// Texel formats the passes read images as: bytes, words, 16-byte vectors.
constexpr VkFormat kBytes = VK_FORMAT_R8_UINT;
constexpr VkFormat kWords = VK_FORMAT_R32_UINT;
constexpr VkFormat kVectors = VK_FORMAT_R32G32B32A32_UINT;

// One binding of a pass's descriptor set, in binding order: a texel view (declared
// SampledRead, or a Storage access for storage texel buffers) or a storage buffer.
struct Binding {
  VkDescriptorType type;
  VkBuffer buffer = VK_NULL_HANDLE;
  VkBufferView view = VK_NULL_HANDLE;
};
Binding texel(const graph::PassContext& ctx, BufferHandle h, VkFormat format) {
  return {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_NULL_HANDLE, ctx.texelView(h, format)};
}
Binding storageTexel(const graph::PassContext& ctx, BufferHandle h, VkFormat format) {
  return {VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_NULL_HANDLE, ctx.texelView(h, format)};
}
Binding storage(const graph::PassContext& ctx, BufferHandle h) {
  return {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ctx.buffer(h), VK_NULL_HANDLE};
}

VkDescriptorSet makeSet(const graph::PassContext& ctx, const gpu::ComputePipeline& pipe,
                        std::initializer_list<Binding> bindings) {
  const VkDescriptorSet set = ctx.descriptors().allocate(pipe.setLayout());
  gpu::DescriptorWriter writer;
  std::uint32_t index = 0;
  for (const Binding& b : bindings) {
    if (b.view) writer.texelBuffer(index++, b.type, b.view);
    else writer.buffer(index++, b.type, b.buffer);
  }
  writer.update(ctx.device(), set);
  return set;
}

void bindSet(const graph::PassContext& ctx, const gpu::ComputePipeline& pipe, std::initializer_list<Binding> bindings) {
  pipe.bind(ctx.cmd());
  pipe.bindSet(ctx.cmd(), makeSet(ctx, pipe, bindings));
}

// Binds `bindings` and dispatches block_grid.glsl's 8 x 32 workgroups over `rect`:
// one invocation per block of `block_width` pixels by `block_rows` rows.
void dispatchBlocks(const graph::PassContext& ctx, const BlockPipeline& block, std::initializer_list<Binding> bindings,
                    const void* push, std::uint32_t push_bytes, const Rect& rect, int block_rows = 1, int block_width = 16) {
  if (rect.empty()) return;
  const gpu::ComputePipeline& pipe = *block.pipeline;
  const bool lanes_down = block.lanes_down;
  bindSet(ctx, pipe, bindings);
  pipe.pushConstants(ctx.cmd(), push, push_bytes);
  const auto columns = static_cast<int>(groups(rect.x1 - rect.x0, block_width));
  const auto rows = static_cast<int>(groups(rect.y1 - rect.y0, block_rows));
  vkCmdDispatch(ctx.cmd(), groups(columns, lanes_down ? 32 : 8), groups(rows, lanes_down ? 8 : 32), 1);
}

}  // namespace

PassRects Frontend::Impl::planRects() const {
  const int w = config.width, h = config.height;
  const int radius = static_cast<int>(half_kernel.size()) - 1;
  PassRects p;
  const Rect full{0, 0, w, h};
  p.classes = alignWords(roi ? *roi : full, 32);
  if (p.classes.empty()) return PassRects{};
  p.sobel = alignWords(grow(p.classes, 1, 1, w, h), 16);
  p.columns = alignWords(grow(p.classes, 2, 2, w, h), 16);
  p.rows = alignWords(grow(p.classes, 2, 2 + radius, w, h), 16);
  p.undistort = alignWords(grow(p.classes, 2 + radius, 2 + radius, w, h), 16);
  p.convert = undistort ? alignWords(grow(p.undistort, map.max_shift + 1, map.max_shift + 1, w, h), 16) : p.undistort;
  return p;
}

void Frontend::Impl::buildGraph() {
  graph = std::make_unique<graph::FrameGraph>(context, config.frames_in_flight);
  graph::FrameGraph& g = *graph;
  const VkDeviceSize pixels = static_cast<VkDeviceSize>(stride) * config.height;
  const bool want_rgba = (config.outputs & kOutputRgba) != 0;
  const bool want_gradient = (config.outputs & kOutputGradient) != 0;
  const VkDeviceSize plane_bytes = static_cast<VkDeviceSize>(plane_words) * config.height * 2 * 4;

  std::vector<gpu::Buffer*> input_ptrs;
  for (auto& b : inputs) input_ptrs.push_back(&b);
  BufferHandle input = g.importBuffer("camera_frame", input_ptrs);

  auto image_push = [this](const Rect& r) {
    return ImagePush{{r.x0, r.y0, r.x1, r.y1}, config.width, config.height, stride};
  };

  // Copies the ROI rows of `source` to the host when `output` was requested. Declared
  // right after the producing pass, before anything writes a newer version.
  auto read_back = [&](FrontendOutput output, BufferHandle source, const char* name) {
    auto it = std::find_if(readbacks.begin(), readbacks.end(), [&](const Readback& r) { return r.output == output; });
    if (it == readbacks.end()) return;
    std::vector<gpu::Buffer*> targets;
    for (auto& b : it->buffers) targets.push_back(&b);
    graph::ImportOptions options;
    options.host_reads_after_frame = true;
    const BufferHandle target = g.importBuffer(std::string("host_") + name, targets, options);
    const VkDeviceSize row_bytes =
        output == kOutputClasses ? VkDeviceSize(plane_words) * 4 : VkDeviceSize(stride) * it->bytes_per_pixel;
    const VkDeviceSize plane_offset = output == kOutputClasses ? VkDeviceSize(plane_words) * 4 * config.height : 0;
    struct Copy {
      BufferHandle target;
    };
    g.addPass<Copy>(
        std::string("readback_") + name, PassKind::Transfer,
        [&](graph::PassBuilder& b, Copy& d) {
          b.read(source, Access::TransferRead);
          d.target = b.write(target, Access::TransferWrite);
        },
        [this, source, row_bytes, plane_offset](const Copy& d, graph::PassContext& ctx) {
          const Rect& r = rects.classes;
          if (r.empty()) return;
          // The ROI rows; bit planes come as two planes, strong then weak.
          const VkDeviceSize first = VkDeviceSize(r.y0) * row_bytes, size = VkDeviceSize(r.y1 - r.y0) * row_bytes;
          const VkBufferCopy regions[2] = {{first, first, size}, {plane_offset + first, plane_offset + first, size}};
          vkCmdCopyBuffer(ctx.cmd(), ctx.buffer(source), ctx.buffer(d.target), plane_offset ? 2 : 1, regions);
        });
  };

  struct Convert {
    BufferHandle gray, rgba;
  };
  // Gray from a luma plane that already has the padded row layout is the frame itself.
  const bool luma_is_gray = !want_rgba && config.width == stride &&
                            (config.format == PixelFormat::Gray8 || config.format == PixelFormat::I420 ||
                             config.format == PixelFormat::NV12);
  Convert conv{input, {}};
  // Then only the luma plane is read: submit() uploads nothing else.
  upload_bytes = luma_is_gray ? static_cast<std::size_t>(config.width) * config.height
                              : frameBytes(config.format, config.width, config.height);
  if (!luma_is_gray)
    conv = g.addPass<Convert>(
        "yuv_convert", PassKind::Compute,
        [&](graph::PassBuilder& b, Convert& d) {
          b.read(input, Access::SampledRead);
          d.gray = b.write(b.createBuffer("gray", {pixels}), Access::StorageWrite);
          // Without an RGBA output the binding still needs a buffer: the gray one serves.
          if (want_rgba) d.rgba = b.write(b.createBuffer("rgba", {pixels * 4}), Access::StorageWrite);
        },
        [this, input, image_push, want_rgba](const Convert& d, graph::PassContext& ctx) {
          const ImagePush pc = image_push(rects.convert);
          dispatchBlocks(ctx, convert,
                        {texel(ctx, input, kWords), storage(ctx, d.gray), storage(ctx, want_rgba ? d.rgba : d.gray),
                         texel(ctx, input, kVectors)},
                        &pc, sizeof(pc), rects.convert);
        });
  BufferHandle gray = conv.gray;
  g.blackboard().put("gray", gray);
  read_back(kOutputGray, gray, "gray");
  if (want_rgba) {
    g.blackboard().put("rgba", conv.rgba);
    read_back(kOutputRgba, conv.rgba, "rgba");
  }

  BufferHandle undistorted = gray;
  if (undistort) {
    const BufferHandle table = g.importBuffer("undistort_map", {&map_table});
    struct Undistort {
      BufferHandle out;
    };
    undistorted = g.addPass<Undistort>(
                       "undistort", PassKind::Compute,
                       [&](graph::PassBuilder& b, Undistort& d) {
                         b.read(gray, Access::SampledRead);
                         b.read(table, Access::SampledRead);
                         d.out = b.write(b.createBuffer("undistorted", {pixels}), Access::StorageWrite);
                       },
                       [this, gray, table, image_push](const Undistort& d, graph::PassContext& ctx) {
                         const RemapPush pc{image_push(rects.undistort), map.frac_bits};
                         dispatchBlocks(ctx, remap,
                                        {texel(ctx, gray, kBytes), texel(ctx, table, kVectors), storage(ctx, d.out)},
                                       &pc, sizeof(pc), rects.undistort);
                       })
                      .out;
  }
  g.blackboard().put("undistorted", undistorted);
  read_back(kOutputUndistorted, undistorted, "undistorted");

  auto gauss_push = [this, image_push](const Rect& r) {
    GaussPush pc{image_push(r), static_cast<std::int32_t>(half_kernel.size() - 1), {}};
    std::copy(half_kernel.begin(), half_kernel.end(), pc.weights);
    return pc;
  };
  BufferHandle blurred_rows = g.addPass<Single>(
                                   "gaussian_rows", PassKind::Compute,
                                   [&](graph::PassBuilder& b, Single& d) {
                                     b.read(undistorted, Access::SampledRead);
                                     d.out = b.write(b.createBuffer("gaussian_rows", {pixels * 2}), Access::StorageWrite);
                                   },
                                   [this, undistorted, gauss_push](const Single& d, graph::PassContext& ctx) {
                                     const GaussPush pc = gauss_push(rects.rows);
                                     dispatchBlocks(ctx, gaussianPipeline(false, pc.radius),
                                                   {texel(ctx, undistorted, kBytes), storage(ctx, d.out),
                                                    texel(ctx, undistorted, kVectors)},
                                                   &pc, sizeof(pc), rects.rows, 1, 32);
                                   })
                                  .out;
  BufferHandle smoothed = g.addPass<Single>(
                               "gaussian_columns", PassKind::Compute,
                               [&](graph::PassBuilder& b, Single& d) {
                                 b.read(blurred_rows, Access::SampledRead);
                                 d.out = b.write(b.createBuffer("smoothed", {pixels}), Access::StorageWrite);
                               },
                               [this, blurred_rows, gauss_push](const Single& d, graph::PassContext& ctx) {
                                 const GaussPush pc = gauss_push(rects.columns);
                                 dispatchBlocks(ctx, gaussianPipeline(true, pc.radius),
                                               {texel(ctx, blurred_rows, kVectors), storage(ctx, d.out)}, &pc, sizeof(pc),
                                               rects.columns, kColumnRows);
                               })
                              .out;
  g.blackboard().put("smoothed", smoothed);
  read_back(kOutputSmoothed, smoothed, "smoothed");

  struct Gradients {
    BufferHandle gradient, magnitude;
  };
  const Gradients& grad = g.addPass<Gradients>(
      "sobel", PassKind::Compute,
      [&](graph::PassBuilder& b, Gradients& d) {
        b.read(smoothed, Access::SampledRead);
        // The (dx, dy) image only when it is read back; NMS needs just magnitude and sector.
        if (want_gradient) d.gradient = b.write(b.createBuffer("gradient", {pixels * 4}), Access::StorageWrite);
        d.magnitude = b.write(b.createBuffer("magnitude_sector", {pixels * 2}), Access::StorageWrite);
      },
      [this, smoothed, image_push, want_gradient](const Gradients& d, graph::PassContext& ctx) {
        const ImagePush pc = image_push(rects.sobel);
        const BufferHandle gradient = want_gradient ? d.gradient : d.magnitude;
        dispatchBlocks(ctx, sobel,
                      {texel(ctx, smoothed, kBytes), storage(ctx, gradient), storage(ctx, d.magnitude),
                       texel(ctx, smoothed, kVectors)},
                      &pc, sizeof(pc), rects.sobel, kSobelRows);
      });
  const BufferHandle magnitude = grad.magnitude;
  g.blackboard().put("magnitude_sector", magnitude);
  if (want_gradient) {
    g.blackboard().put("gradient", grad.gradient);
    read_back(kOutputGradient, grad.gradient, "gradient");
  }

  const BufferHandle nms_classes =
      g.addPass<Single>(
           "canny_nms", PassKind::Compute,
           [&](graph::PassBuilder& b, Single& d) {
             b.read(magnitude, Access::SampledRead);
             d.out = b.write(b.createBuffer("edge_planes", {plane_bytes}), Access::StorageWrite);
           },
           [this, magnitude, image_push](const Single& d, graph::PassContext& ctx) {
             const Rect& r = rects.classes;
             if (r.empty()) return;
             const NmsPush pc{image_push(r), plane_words, static_cast<std::int32_t>(std::floor(params.low)),
                              static_cast<std::int32_t>(std::floor(params.high))};
             dispatchBlocks(ctx, nms, {texel(ctx, magnitude, kVectors), storage(ctx, d.out)}, &pc, sizeof(pc), r,
                            kNmsRows, 32);
           })
          .out;
  read_back(kOutputClasses, nms_classes, "classes");
  BufferHandle classes = nms_classes;
  const int rounds = config.hysteresis_rounds;
  struct Hysteresis {
    BufferHandle classes, state;
  };
  classes = g.addPass<Hysteresis>(
                 "canny_hysteresis", PassKind::Compute,
                 [&](graph::PassBuilder& b, Hysteresis& d) {
                   d.classes = b.write(classes, Access::StorageReadWrite);
                   // Per round its indirect dispatch size; round 0 is dispatched directly.
                   BufferHandle state = b.createBuffer("hysteresis_rounds", {static_cast<VkDeviceSize>(rounds * 3 * 4)});
                   state = b.write(state, Access::TransferWrite);
                   state = b.write(state, Access::StorageReadWrite);
                   d.state = b.read(state, Access::IndirectRead);
                 },
                 [this, rounds](const Hysteresis& d, graph::PassContext& ctx) {
                   const Rect& r = rects.classes;
                   if (r.empty()) return;
                   VkCommandBuffer cmd = ctx.cmd();
                   const VkBuffer state = ctx.buffer(d.state);
                   vkCmdFillBuffer(cmd, state, 0, VK_WHOLE_SIZE, 0);
                   ctx.barrierBetweenCommands();
                   // Two invocations (forwards, backwards) per column of four plane words and per row.
                   const std::uint32_t round_groups =
                       groups(2 * (((r.x1 / 32 + 3) / 4) - (r.x0 / 32) / 4) + 2 * (r.y1 - r.y0), 8);
                   sweep->bind(cmd);
                   sweep->bindSet(cmd, makeSet(ctx, *sweep, {storageTexel(ctx, d.classes, kWords), storage(ctx, d.state),
                                                             storageTexel(ctx, d.classes, kVectors)}));
                   for (int round = 0; round < rounds; ++round) {
                     const SweepPush sp{{r.x0 / 32, r.y0, r.x1 / 32, r.y1}, plane_words, round, config.height, rounds,
                                        round_groups};
                     sweep->pushConstants(cmd, sp);
                     if (round == 0) vkCmdDispatch(cmd, round_groups, 1, 1);
                     else vkCmdDispatchIndirect(cmd, state, 4u * static_cast<VkDeviceSize>(3 * round));
                     if (round + 1 < rounds) ctx.barrierBetweenCommands();
                   }
                 })
                .classes;
  g.blackboard().put("edge_bits", classes);  // the strong plane comes first

  BufferHandle edge_image = g.addPass<Single>(
                                 "canny_edges", PassKind::Compute,
                                 [&](graph::PassBuilder& b, Single& d) {
                                   b.read(classes, Access::SampledRead);
                                   d.out = b.write(b.createBuffer("edges", {pixels}), Access::StorageWrite);
                                 },
                                 [this, classes, image_push](const Single& d, graph::PassContext& ctx) {
                                   // The class rectangle is 32-aligned and may pass the 16-aligned stride.
                                   Rect r = rects.classes;
                                   r.x1 = std::min(r.x1, stride);
                                   const EdgesPush pc{image_push(r), plane_words};
                                   dispatchBlocks(ctx, edges, {texel(ctx, classes, kWords), storage(ctx, d.out)}, &pc,
                                                 sizeof(pc), r, 1, 32);
                                 })
                                .out;
  g.blackboard().put("edges", edge_image);
  read_back(kOutputEdges, edge_image, "edges");

  if (config.extend) config.extend(g);
  g.compile();
}

}  // namespace sensable::image
