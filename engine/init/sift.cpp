// GPU SIFT: the pyramid plan (octave sizes, blur kernels), the frame graph of five
// passes, and the host side that turns the compacted records into keypoints.
#include "engine/init/sift.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <tuple>

#include "engine/core/error.h"
#include "engine/gpu/context.h"
#include "engine/gpu/descriptors.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/shader_registry.h"
#include "engine/graph/frame_graph.h"

namespace sensable::init {
namespace {

using graph::Access;
using graph::BufferHandle;

constexpr int kMaxRadius = 23;  // the blur shaders' MAX_RADIUS (push constants hold 128 bytes)
constexpr int kBorder = 5;      // SIFT_IMG_BORDER: no extrema closer to an octave's edge
constexpr double kInitialSigma = 0.5;  // assumed blur of the camera image (SIFT_INIT_SIGMA)
constexpr std::uint32_t kRecordHeader = 16;  // bytes before the records: the count, padded
constexpr VkFormat kFloats = VK_FORMAT_R32_SFLOAT;          // texel views: one float
constexpr VkFormat kVectors = VK_FORMAT_R32G32B32A32_SFLOAT;  // or four

struct BasePush {
  std::int32_t src_width, src_height, width, height, stride, dst_offset, upsample;
};
struct DownsamplePush {
  std::int32_t src_offset, src_stride, dst_offset, width, height, stride;
};
struct RowsPush {
  std::int32_t src_offset, dst_offset, width, height, stride;
  std::int32_t first, skip_from, skip;  // which blocks of eight outputs this dispatch covers
  float weights[kMaxRadius + 1];
};
struct ColumnsPush {
  std::int32_t dst_offset, below_offset, dog_offset, height, stride;
  std::int32_t first, skip_from, skip;
  float weights[kMaxRadius + 1];
};
static_assert(sizeof(RowsPush) <= 128 && sizeof(ColumnsPush) <= 128, "Vulkan guarantees 128 bytes of push constants");

// The blocks of eight outputs along one axis whose windows stay inside the image (lo
// to hi, inclusive), cut to whole workgroups of `group` blocks: [start, start + count).
// The blur runs them without a border test and the rest, separately, with reflection.
struct BlockRange {
  int start = 0, count = 0;
};
BlockRange interiorBlocks(int lo, int hi, int group) {
  if (hi < lo) return {};
  return {lo, (hi - lo + 1) / group * group};
}

int floorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
struct ExtremaPush {
  std::int32_t dog_offset, width, height, stride, octave;
  float threshold;
  std::uint32_t capacity;
};
struct RefinePush {
  std::int32_t layers;
  float contrast, edge, sigma;
  std::uint32_t capacity, found_capacity;
};
struct OrientationPush {
  std::uint32_t capacity, candidate_capacity;
  std::int32_t layers_per_octave;
};
struct GpuOctave {
  std::int32_t offset, width, height, stride, dog_offset, pad[3];
};
struct GpuOriented {
  float where[4];  // x, y, sigma (octave pixels), response
  float extra[4];  // orientation (degrees), octave, layer, 0
};
static_assert(sizeof(RowsPush) <= 128 && sizeof(ColumnsPush) <= 128 && sizeof(GpuOriented) == 32);

struct Octave {
  int width = 0, height = 0;
  int stride = 0;               // floats per row: the width padded to 8, for aligned vector loads
  std::int32_t layerFloats() const { return stride * height; }
  std::int32_t offset = 0;      // first float of Gaussian layer 0
  std::int32_t dog_offset = 0;  // first float of DoG layer 0
};

std::uint32_t groups(int n, int per) { return std::uint32_t((n + per - 1) / per); }

// Binds `pipe` with a texel view of `texel` at binding 0 and `storage` at 1, 2, ...:
// the layout of every pass after the pyramid.
void bindTexelAndStorage(graph::PassContext& ctx, const gpu::ComputePipeline& pipe, BufferHandle texel, VkFormat format,
                         std::initializer_list<BufferHandle> storage) {
  const VkDescriptorSet set = ctx.descriptors().allocate(pipe.setLayout());
  gpu::DescriptorWriter writer;
  writer.texelBuffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, ctx.texelView(texel, format));
  std::uint32_t binding = 1;
  for (BufferHandle b : storage) writer.buffer(binding++, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ctx.buffer(b));
  writer.update(ctx.device(), set);
  pipe.bind(ctx.cmd());
  pipe.bindSet(ctx.cmd(), set);
}

void copyWeights(const std::vector<float>& kernel, float* out) {
  std::fill(out, out + kMaxRadius + 1, 0.0f);
  std::copy(kernel.begin(), kernel.end(), out);
}

}  // namespace

std::vector<float> siftGaussianHalfKernel(double sigma) {
  const int size = int(std::lround(sigma * 8 + 1)) | 1;
  const int radius = size / 2;
  std::vector<double> w(std::size_t(radius) + 1);
  double sum = 0;
  for (int i = 0; i <= radius; ++i) {
    w[std::size_t(i)] = std::exp(-0.5 * i * i / (sigma * sigma));
    sum += i == 0 ? w[0] : 2 * w[std::size_t(i)];
  }
  std::vector<float> out;
  for (double v : w) out.push_back(float(v / sum));
  return out;
}

struct Sift::Impl {
  Impl(gpu::Context& context, int width, int height, const SiftOptions& options);
  void buildGraph();
  const gpu::ComputePipeline& blurPipeline(bool columns, int radius, bool border);
  void recordPyramid(graph::PassContext& ctx, BufferHandle input, BufferHandle pyramid, BufferHandle tmp, BufferHandle dog);

  gpu::Context& context;
  int width, height;
  SiftOptions options;
  std::vector<Octave> octaves;
  int layers = 0;  // Gaussian layers per octave: octave_layers + 3
  std::vector<float> base_kernel;
  std::vector<std::vector<float>> layer_kernels;  // [i]: from layer i - 1 to layer i (index 0 unused)
  std::size_t pyramid_floats = 0, dog_floats = 0, tmp_floats = 0;

  std::unique_ptr<gpu::ComputePipeline> base, downsample, extrema, refine, orientation, descriptor;
  std::map<std::tuple<bool, int, bool>, std::unique_ptr<gpu::ComputePipeline>> blurs;  // columns, radius, border
  gpu::Buffer input, octave_table, pyramid, dog, tmp, found, refine_args, candidates, orient_args, oriented, descriptor_args, descriptors;
  std::unique_ptr<graph::FrameGraph> graph;
};

Sift::Impl::Impl(gpu::Context& ctx, int w, int h, const SiftOptions& opt) : context(ctx), width(w), height(h), options(opt) {
  const char* src = "SIFT";
  if (w < 2 * kBorder + 3 || h < 2 * kBorder + 3)
    throw InputError(src, "image size", std::to_string(w) + "x" + std::to_string(h) + " is too small for one octave (13x13 at least)");
  if (opt.octave_layers < 1 || opt.octave_layers > 8) throw InputError(src, "octave_layers", "must be in [1, 8]");
  if (!(opt.sigma > 0.5 && opt.sigma <= 4)) throw InputError(src, "sigma", "must be in (0.5, 4]");
  if (!(opt.contrast_threshold >= 0) || !std::isfinite(opt.contrast_threshold))
    throw InputError(src, "contrast_threshold", "must be finite and not negative");
  if (!(opt.edge_threshold > 0) || !std::isfinite(opt.edge_threshold)) throw InputError(src, "edge_threshold", "must be positive");
  if (opt.capacity < 1 || opt.capacity > (1 << 22)) throw InputError(src, "capacity", "must be in [1, 4194304]");
  if (opt.max_features < 0) throw InputError(src, "max_features", "must not be negative");

  layers = opt.octave_layers + 3;
  const int base_w = opt.upsample ? 2 * w : w, base_h = opt.upsample ? 2 * h : h;
  // cv::SIFT's octave count, counted from the (possibly doubled) first octave.
  const int count = int(std::lround(std::log2(double(std::min(base_w, base_h))) - 2)) + (opt.upsample ? 1 : 0);
  std::int32_t offset = 0, dog_offset = 0;
  for (int o = 0, ow = base_w, oh = base_h; o < count && ow > 0 && oh > 0; ++o, ow /= 2, oh /= 2) {
    const Octave octave{ow, oh, (ow + 7) / 8 * 8, offset, dog_offset};
    octaves.push_back(octave);
    offset += octave.layerFloats() * layers;
    dog_offset += octave.layerFloats() * (layers - 1);
  }
  pyramid_floats = std::size_t(offset), dog_floats = std::size_t(dog_offset);
  tmp_floats = std::size_t(octaves[0].layerFloats());

  const double s0 = opt.sigma;
  const double given = opt.upsample ? 2 * kInitialSigma : kInitialSigma;
  base_kernel = siftGaussianHalfKernel(std::sqrt(std::max(s0 * s0 - given * given, 0.01)));
  const double k = std::pow(2.0, 1.0 / opt.octave_layers);
  layer_kernels.resize(std::size_t(layers));
  for (int i = 1; i < layers; ++i) {
    const double previous = std::pow(k, i - 1) * s0, total = previous * k;
    layer_kernels[std::size_t(i)] = siftGaussianHalfKernel(std::sqrt(total * total - previous * previous));
  }
  for (const auto& kernel : layer_kernels)
    if (int(kernel.size()) - 1 > kMaxRadius) throw InputError(src, "sigma, octave_layers", "give a blur wider than the shaders' radius 23");

  auto make = [&](const char* shader, std::vector<VkDescriptorType> bindings, std::uint32_t push_bytes) {
    gpu::PipelineLayoutDesc layout{std::move(bindings), push_bytes};
    return std::make_unique<gpu::ComputePipeline>(ctx, shader, gpu::engineShader(shader), layout);
  };
  constexpr VkDescriptorType kTexel = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStorage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  base = make("sift_base_comp", {kTexel, kStorage}, sizeof(BasePush));
  downsample = make("sift_downsample_comp", {kTexel, kStorage}, sizeof(DownsamplePush));
  extrema = make("sift_extrema_comp", {kTexel, kStorage, kStorage}, sizeof(ExtremaPush));
  refine = make("sift_refine_comp", {kTexel, kStorage, kStorage, kStorage, kStorage}, sizeof(RefinePush));
  orientation = make("sift_orientation_comp", {kTexel, kStorage, kStorage, kStorage, kStorage}, sizeof(OrientationPush));
  descriptor = make("sift_descriptor_comp", {kTexel, kStorage, kStorage, kStorage}, sizeof(std::uint32_t));

  const VkBufferUsageFlags texel = VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT;
  const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  input = gpu::Buffer(ctx, VkDeviceSize(w) * h, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, gpu::MemoryUsage::HostUpload);
  std::vector<GpuOctave> table;
  for (const Octave& o : octaves) table.push_back({o.offset, o.width, o.height, o.stride, o.dog_offset, {}});
  octave_table = gpu::Buffer(ctx, table.size() * sizeof(GpuOctave), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::HostUpload);
  std::memcpy(octave_table.mapped(), table.data(), table.size() * sizeof(GpuOctave));
  pyramid = gpu::Buffer(ctx, pyramid_floats * 4, texel | storage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                        opt.read_pyramid ? gpu::MemoryUsage::HostReadback : gpu::MemoryUsage::DeviceLocal);
  dog = gpu::Buffer(ctx, dog_floats * 4, texel | storage, gpu::MemoryUsage::DeviceLocal);
  tmp = gpu::Buffer(ctx, tmp_floats * 4, texel | storage, gpu::MemoryUsage::DeviceLocal);
  const auto cap = VkDeviceSize(opt.capacity);
  // Several orientations per extremum: room for half as many again.
  // Extrema before refinement: refinement and the contrast test reject most.
  found = gpu::Buffer(ctx, kRecordHeader + cap * 4 * 8, storage, gpu::MemoryUsage::DeviceLocal);
  refine_args = gpu::Buffer(ctx, 16, storage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT, gpu::MemoryUsage::DeviceLocal);
  candidates = gpu::Buffer(ctx, kRecordHeader + cap * 32, storage, gpu::MemoryUsage::HostReadback);
  oriented = gpu::Buffer(ctx, kRecordHeader + cap * 2 * 32, storage, gpu::MemoryUsage::HostReadback);
  descriptors = gpu::Buffer(ctx, cap * 2 * 128, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::HostReadback);
  orient_args = gpu::Buffer(ctx, 16, storage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT, gpu::MemoryUsage::DeviceLocal);
  descriptor_args = gpu::Buffer(ctx, 16, storage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT, gpu::MemoryUsage::DeviceLocal);
  buildGraph();
}

const gpu::ComputePipeline& Sift::Impl::blurPipeline(bool columns, int radius, bool border) {
  auto& slot = blurs[{columns, radius, border}];
  if (!slot) {
    const char* shader = columns ? "sift_blur_columns_comp" : "sift_blur_rows_comp";
    gpu::PipelineLayoutDesc layout;
    constexpr VkDescriptorType kTexel = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStorage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    layout.bindings = columns ? std::vector<VkDescriptorType>{kTexel, kTexel, kStorage, kStorage}
                              : std::vector<VkDescriptorType>{kTexel, kTexel, kStorage};
    layout.push_constant_bytes = columns ? sizeof(ColumnsPush) : sizeof(RowsPush);
    const gpu::SpecializationConstant constants[2] = {{0, std::uint32_t(radius)}, {1, border ? 1u : 0u}};
    slot = std::make_unique<gpu::ComputePipeline>(context, shader, gpu::engineShader(shader), layout,
                                                  std::span<const gpu::SpecializationConstant>(constants, 2));
  }
  return *slot;
}

// Every layer of every octave, in order; a barrier after each dispatch because each
// reads what the one before wrote.
void Sift::Impl::recordPyramid(graph::PassContext& ctx, BufferHandle in, BufferHandle pyr, BufferHandle scratch, BufferHandle dogs) {
  VkCommandBuffer cmd = ctx.cmd();
  std::map<const gpu::ComputePipeline*, VkDescriptorSet> sets;
  auto bindBlur = [&](const gpu::ComputePipeline& pipe, bool columns) {
    auto [it, fresh] = sets.try_emplace(&pipe, VK_NULL_HANDLE);
    if (fresh) {
      it->second = ctx.descriptors().allocate(pipe.setLayout());
      constexpr VkDescriptorType kTexel = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStorage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      gpu::DescriptorWriter writer;
      if (columns)
        writer.texelBuffer(0, kTexel, ctx.texelView(scratch, kVectors)).texelBuffer(1, kTexel, ctx.texelView(pyr, kVectors))
            .buffer(2, kStorage, ctx.buffer(pyr)).buffer(3, kStorage, ctx.buffer(dogs));
      else
        writer.texelBuffer(0, kTexel, ctx.texelView(pyr, kFloats)).texelBuffer(1, kTexel, ctx.texelView(pyr, kVectors))
            .buffer(2, kStorage, ctx.buffer(scratch));
      writer.update(ctx.device(), it->second);
    }
    pipe.bind(cmd);
    pipe.bindSet(cmd, it->second);
  };
  // Blurs pyramid layer `from` into layer `to` (the same for the first layer), writing
  // the DoG `to - 1` when `dog_offset` is not negative.
  // Each half runs as two dispatches, the interior without a border test and then the
  // edges with reflection (lavapipe would run both sides of a per-pixel branch).
  auto halves = [&](bool columns, int radius, auto push, int blocks, BlockRange interior, auto dispatch) {
    if (interior.count > 0) {
      push.first = interior.start, push.skip_from = std::numeric_limits<std::int32_t>::max(), push.skip = 0;
      const gpu::ComputePipeline& p = blurPipeline(columns, radius, false);
      bindBlur(p, columns);
      p.pushConstants(cmd, push);
      dispatch(interior.count);
      ctx.barrierBetweenCommands();
    }
    if (blocks > interior.count) {
      push.first = 0, push.skip_from = interior.start, push.skip = interior.count;
      const gpu::ComputePipeline& p = blurPipeline(columns, radius, true);
      bindBlur(p, columns);
      p.pushConstants(cmd, push);
      dispatch(blocks - interior.count);
      ctx.barrierBetweenCommands();
    }
  };
  // Blurs pyramid layer `from` into layer `to` (the same for the first layer), writing
  // the DoG `to - 1` when `dog_offset` is not negative.
  auto blur = [&](const Octave& o, std::int32_t from, std::int32_t to, const std::vector<float>& kernel, std::int32_t dog_offset) {
    const int radius = int(kernel.size()) - 1;
    // The rows shader's window: LEAD floats before its eight outputs, VECTORS texels.
    const int lead = (radius + 3) / 4 * 4, vectors = (lead + 8 + radius + 3) / 4;
    RowsPush rows{from, 0, o.width, o.height, o.stride, 0, 0, 0, {}};
    copyWeights(kernel, rows.weights);
    halves(false, radius, rows, groups(o.width, 8), interiorBlocks((lead + 7) / 8, floorDiv(o.width + lead - 4 * vectors, 8), 16),
           [&](int blocks) { vkCmdDispatch(cmd, groups(blocks, 16), groups(o.height, 4), 1); });
    ColumnsPush cols{to, dog_offset >= 0 ? from : -1, std::max(dog_offset, 0), o.height, o.stride, 0, 0, 0, {}};
    copyWeights(kernel, cols.weights);
    halves(true, radius, cols, groups(o.height, 8), interiorBlocks((radius + 7) / 8, floorDiv(o.height - radius - 8, 8), 4),
           [&](int blocks) { vkCmdDispatch(cmd, groups(o.stride / 4, 16), groups(blocks, 4), 1); });
  };
  auto simpleSet = [&](const gpu::ComputePipeline& pipe, VkBufferView src) {
    const VkDescriptorSet set = ctx.descriptors().allocate(pipe.setLayout());
    gpu::DescriptorWriter().texelBuffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, src)
        .buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ctx.buffer(pyr))
        .update(ctx.device(), set);
    pipe.bind(cmd);
    pipe.bindSet(cmd, set);
  };
  for (std::size_t i = 0; i < octaves.size(); ++i) {
    const Octave& o = octaves[i];
    const std::int32_t layer_floats = o.layerFloats();
    if (i == 0) {
      simpleSet(*base, ctx.texelView(in, VK_FORMAT_R8_UINT));
      base->pushConstants(cmd, BasePush{width, height, o.width, o.height, o.stride, o.offset, options.upsample ? 1 : 0});
      vkCmdDispatch(cmd, groups(o.width, 16), groups(o.height, 4), 1);
      ctx.barrierBetweenCommands();
      blur(o, o.offset, o.offset, base_kernel, -1);
    } else {
      const Octave& p = octaves[i - 1];
      simpleSet(*downsample, ctx.texelView(pyr, kFloats));
      downsample->pushConstants(
          cmd, DownsamplePush{p.offset + options.octave_layers * p.layerFloats(), p.stride, o.offset, o.width, o.height, o.stride});
      vkCmdDispatch(cmd, groups(o.width, 16), groups(o.height, 4), 1);
      ctx.barrierBetweenCommands();
    }
    for (int l = 1; l < layers; ++l)
      blur(o, o.offset + (l - 1) * layer_floats, o.offset + l * layer_floats, layer_kernels[std::size_t(l)],
           o.dog_offset + (l - 1) * layer_floats);
  }
}

void Sift::Impl::buildGraph() {
  graph = std::make_unique<graph::FrameGraph>(context, 1);
  graph::FrameGraph& g = *graph;
  graph::ImportOptions host_read;
  host_read.host_reads_after_frame = true;
  BufferHandle in = g.importBuffer("sift_input", {&input});
  BufferHandle table = g.importBuffer("sift_octaves", {&octave_table});
  BufferHandle pyr = g.importBuffer("sift_gaussians", {&pyramid}, options.read_pyramid ? host_read : graph::ImportOptions{});
  BufferHandle scratch = g.importBuffer("sift_rows", {&tmp});
  BufferHandle dogs = g.importBuffer("sift_dog", {&dog});
  BufferHandle cand = g.importBuffer("sift_candidates", {&candidates}, host_read);
  BufferHandle cand_args = g.importBuffer("sift_orientation_args", {&orient_args});
  BufferHandle orient = g.importBuffer("sift_keypoints", {&oriented}, host_read);
  BufferHandle desc_args = g.importBuffer("sift_descriptor_args", {&descriptor_args});
  BufferHandle desc = g.importBuffer("sift_descriptors", {&descriptors}, host_read);

  BufferHandle found_list = g.importBuffer("sift_extrema_found", {&found});
  BufferHandle found_args = g.importBuffer("sift_refine_args", {&refine_args});

  struct Reset {
    BufferHandle found, found_args, cand, cand_args, orient, desc_args;
  };
  const Reset& reset = g.addPass<Reset>(
      "sift_reset_counters", graph::PassKind::Transfer,
      [&](graph::PassBuilder& b, Reset& d) {
        d.found = b.write(found_list, Access::TransferWrite);
        d.found_args = b.write(found_args, Access::TransferWrite);
        d.cand = b.write(cand, Access::TransferWrite);
        d.cand_args = b.write(cand_args, Access::TransferWrite);
        d.orient = b.write(orient, Access::TransferWrite);
        d.desc_args = b.write(desc_args, Access::TransferWrite);
      },
      [](const Reset& d, graph::PassContext& ctx) {
        const std::uint32_t zero[4] = {0, 0, 0, 0}, args[4] = {0, 1, 1, 0};
        for (BufferHandle list : {d.found, d.cand, d.orient}) vkCmdUpdateBuffer(ctx.cmd(), ctx.buffer(list), 0, sizeof zero, zero);
        for (BufferHandle dispatch : {d.found_args, d.cand_args, d.desc_args})
          vkCmdUpdateBuffer(ctx.cmd(), ctx.buffer(dispatch), 0, sizeof args, args);
      });

  struct Pyramid {
    BufferHandle pyr, scratch, dog;
  };
  const Pyramid& built = g.addPass<Pyramid>(
      "sift_pyramid", graph::PassKind::Compute,
      [&](graph::PassBuilder& b, Pyramid& d) {
        // Each layer is read through texel fetches (they vectorise on CPU devices) and
        // written through storage, so both buffers carry both accesses.
        b.read(in, Access::SampledRead);
        b.read(pyr, Access::SampledRead);
        b.read(scratch, Access::SampledRead);
        d.pyr = b.write(pyr, Access::StorageReadWrite);
        d.scratch = b.write(scratch, Access::StorageWrite);
        d.dog = b.write(dogs, Access::StorageWrite);
      },
      [this, in](const Pyramid& d, graph::PassContext& ctx) { recordPyramid(ctx, in, d.pyr, d.scratch, d.dog); });

  struct Extrema {
    BufferHandle found, found_args;
  };
  const Extrema& extremes = g.addPass<Extrema>(
      "sift_extrema", graph::PassKind::Compute,
      [&](graph::PassBuilder& b, Extrema& d) {
        b.read(built.dog, Access::SampledRead);
        d.found = b.write(reset.found, Access::StorageReadWrite);
        d.found_args = b.write(reset.found_args, Access::StorageReadWrite);
      },
      [this, dogs = built.dog](const Extrema& d, graph::PassContext& ctx) {
        bindTexelAndStorage(ctx, *extrema, dogs, kVectors, {d.found, d.found_args});
        // cv::SIFT's pre-test threshold: half the contrast threshold, in 0..255 units, floored.
        const float threshold = std::floor(0.5 * options.contrast_threshold / options.octave_layers * 255);
        for (std::size_t i = 0; i < octaves.size(); ++i) {
          const Octave& o = octaves[i];
          if (o.width <= 2 * kBorder || o.height <= 2 * kBorder) continue;
          extrema->pushConstants(ctx.cmd(), ExtremaPush{o.dog_offset, o.width, o.height, o.stride, int(i), threshold,
                                                        std::uint32_t(options.capacity) * 4});
          vkCmdDispatch(ctx.cmd(), groups(groups(o.width - kBorder, 4), 16), groups(o.height - 2 * kBorder, 4),
                        std::uint32_t(options.octave_layers));
        }
      });

  // Refinement and orientation both run over a compacted list by indirect dispatch
  // and append to the next list, sizing the dispatch after them.
  struct Appended {
    BufferHandle list, args;
  };
  auto appendPass = [&](const char* name, const gpu::ComputePipeline& pipe, BufferHandle texel, BufferHandle list, BufferHandle args,
                        BufferHandle out_list, BufferHandle out_args, auto push, bool list_after_table) -> const Appended& {
    return g.addPass<Appended>(
        name, graph::PassKind::Compute,
        [&](graph::PassBuilder& b, Appended& d) {
          b.read(texel, Access::SampledRead);
          b.read(list, Access::StorageRead);
          b.read(args, Access::IndirectRead);
          b.read(table, Access::StorageRead);
          d.list = b.write(out_list, Access::StorageReadWrite);
          d.args = b.write(out_args, Access::StorageReadWrite);
        },
        [&pipe, texel, list, args, table, push, list_after_table](const Appended& d, graph::PassContext& ctx) {
          // The two shaders order their bindings differently (see sift_refine.comp, sift_orientation.comp).
          if (list_after_table) bindTexelAndStorage(ctx, pipe, texel, kFloats, {d.list, d.args, list, table});
          else bindTexelAndStorage(ctx, pipe, texel, kFloats, {list, table, d.list, d.args});
          pipe.pushConstants(ctx.cmd(), push);
          vkCmdDispatchIndirect(ctx.cmd(), ctx.buffer(args), 0);
        });
  };
  const Appended& refined =
      appendPass("sift_refine", *refine, built.dog, extremes.found, extremes.found_args, reset.cand, reset.cand_args,
                 RefinePush{options.octave_layers, float(options.contrast_threshold), float(options.edge_threshold), float(options.sigma),
                            std::uint32_t(options.capacity), std::uint32_t(options.capacity) * 4},
                 true);
  const Appended& turned =
      appendPass("sift_orientation", *orientation, built.pyr, refined.list, refined.args, reset.orient, reset.desc_args,
                 OrientationPush{std::uint32_t(options.capacity) * 2, std::uint32_t(options.capacity), layers}, false);

  struct Describe {
    BufferHandle desc;
  };
  g.addPass<Describe>(
      "sift_descriptors", graph::PassKind::Compute,
      [&](graph::PassBuilder& b, Describe& d) {
        b.read(built.pyr, Access::SampledRead);
        b.read(turned.list, Access::StorageRead);
        b.read(table, Access::StorageRead);
        b.read(turned.args, Access::IndirectRead);
        d.desc = b.write(desc, Access::StorageWrite);
      },
      [this, pyr = built.pyr, k = turned.list, table, args = turned.args](const Describe& d, graph::PassContext& ctx) {
        bindTexelAndStorage(ctx, *descriptor, pyr, kFloats, {k, table, d.desc});
        descriptor->pushConstants(ctx.cmd(), std::uint32_t(options.capacity) * 2);
        vkCmdDispatchIndirect(ctx.cmd(), ctx.buffer(args), 0);
      });
  g.compile();
}

Sift::Sift(gpu::Context& context, int width, int height, const SiftOptions& options)
    : impl_(std::make_unique<Impl>(context, width, height, options)) {}
Sift::~Sift() = default;

int Sift::octaves() const { return int(impl_->octaves.size()); }
const graph::FrameTimings& Sift::timings() const { return impl_->graph->timings(); }
void Sift::setGpuTimestamps(bool enabled) { impl_->graph->setGpuTimestamps(enabled); }

SiftFeatures Sift::detect(std::span<const std::uint8_t> gray) {
  Impl& m = *impl_;
  const std::size_t expected = std::size_t(m.width) * std::size_t(m.height);
  if (gray.size() != expected)
    throw InputError("SIFT", "image", "expected " + std::to_string(expected) + " bytes (" + std::to_string(m.width) + "x" +
                                          std::to_string(m.height) + " gray), got " + std::to_string(gray.size()));
  m.graph->beginFrame();
  std::memcpy(m.input.mapped(), gray.data(), gray.size());
  m.graph->execute();
  m.graph->wait();

  std::uint32_t found = 0, kept = 0;
  std::memcpy(&found, m.candidates.mapped(), 4);
  std::memcpy(&kept, m.oriented.mapped(), 4);
  const auto capacity = std::uint32_t(m.options.capacity);
  SiftFeatures out;
  out.dropped = int(found > capacity ? found - capacity : 0) + int(kept > 2 * capacity ? kept - 2 * capacity : 0);
  if (out.dropped > 0)
    spdlog::warn("SIFT: {} features did not fit the GPU buffers and were dropped (raise SiftOptions::capacity, now {})", out.dropped,
                 capacity);
  const std::uint32_t n = std::min(kept, 2 * capacity);
  const auto* records = reinterpret_cast<const GpuOriented*>(m.oriented.mapped() + kRecordHeader);
  const int first_octave = m.options.upsample ? -1 : 0;
  std::vector<SiftKeypoint> keys(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const GpuOriented& r = records[i];
    const int octave = int(r.extra[1]) + first_octave;
    const float scale = std::ldexp(1.0f, octave);
    float angle = 360.0f - r.extra[0];
    if (std::abs(angle - 360.0f) < 1.1920929e-7f) angle = 0;
    keys[i] = {r.where[0] * scale, r.where[1] * scale, r.where[2] * scale * 2, angle, r.where[3], octave, int(r.extra[2])};
  }
  // The GPU appends in no fixed order; sort (as cv::KeyPointsFilter) and drop the exact
  // duplicates two extrema converging on one point make, then keep the strongest.
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  auto key = [&](std::uint32_t i) { return std::tie(keys[i].x, keys[i].y, keys[i].size, keys[i].angle); };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return key(a) != key(b) ? key(a) < key(b) : keys[a].response > keys[b].response;
  });
  order.erase(std::unique(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) == key(b); }), order.end());
  if (m.options.max_features > 0 && order.size() > std::size_t(m.options.max_features)) {
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a].response > keys[b].response; });
    order.resize(std::size_t(m.options.max_features));
  }
  out.keypoints.reserve(order.size());
  out.descriptors.resize(Eigen::Index(order.size()), 128);
  const std::uint8_t* desc = m.descriptors.mapped();
  for (std::size_t i = 0; i < order.size(); ++i) {
    out.keypoints.push_back(keys[order[i]]);
    std::memcpy(out.descriptors.row(Eigen::Index(i)).data(), desc + std::size_t(order[i]) * 128, 128);
  }
  return out;
}

std::vector<float> Sift::gaussianLayer(int octave, int layer, int* width, int* height) const {
  const Impl& m = *impl_;
  if (!m.options.read_pyramid) throw Error("SIFT: gaussianLayer needs SiftOptions::read_pyramid");
  if (octave < 0 || octave >= int(m.octaves.size()) || layer < 0 || layer >= m.layers)
    throw InputError("SIFT", "octave, layer", "out of range");
  const Octave& o = m.octaves[std::size_t(octave)];
  if (width) *width = o.width;
  if (height) *height = o.height;
  const auto* first = reinterpret_cast<const float*>(m.pyramid.mapped()) + o.offset + std::size_t(layer) * std::size_t(o.layerFloats());
  std::vector<float> out;
  for (int y = 0; y < o.height; ++y) out.insert(out.end(), first + std::size_t(y) * o.stride, first + std::size_t(y) * o.stride + o.width);
  return out;
}

Features SiftFeatures::toFeatures() const {
  Features f;
  f.descriptors = descriptors.cast<float>();
  for (const SiftKeypoint& k : keypoints) f.points.emplace_back(k.x, k.y);
  return f;
}

}  // namespace sensable::init
