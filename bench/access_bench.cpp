#include "bench/access_bench.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstring>
#include <map>

#include "bench/bench_util.h"
#include "engine/core/error.h"
#include "engine/gpu/context.h"
#include "engine/gpu/descriptors.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/shader_registry.h"
#include "engine/gpu/transfer.h"
#include "engine/graph/frame_graph.h"

namespace sensable::bench {
namespace {

constexpr int kOutputsPerInvocation = 2;  // access_probe.comp's OUTPUTS

std::size_t formIndex(AccessForm form) { return static_cast<std::size_t>(form); }

}  // namespace

const char* accessFormName(AccessForm form) {
  switch (form) {
    case AccessForm::NoLoads: return "no loads (stores only)";
    case AccessForm::TexelFetch: return "texel fetch";
    case AccessForm::StorageLoad: return "storage-buffer load";
  }
  return "?";
}

struct AccessProbe::Impl {
  gpu::Context& context;
  std::size_t count;
  gpu::Buffer source;
  gpu::Buffer outputs[3];
  std::unique_ptr<gpu::ComputePipeline> pipelines[3];
  std::unique_ptr<graph::FrameGraph> graphs[3];

  Impl(gpu::Context& ctx, std::size_t n, std::span<const float> values) : context(ctx), count(n) {
    const std::size_t loads = n + kTaps - 1;
    if (n == 0 || n > kMaxAccessCount)
      throw InputError("bench access", "--count", "must be from 1 to " + std::to_string(kMaxAccessCount) + " vec4s");
    if (values.size() != 4 * loads)
      throw InputError("bench access", "source", std::to_string(values.size()) + " floats, expected " + std::to_string(4 * loads));
    if (loads > ctx.limits().maxTexelBufferElements)
      throw InputError("bench access", "--count",
                       std::to_string(loads) + " texels exceed this device's maxTexelBufferElements, " +
                           std::to_string(ctx.limits().maxTexelBufferElements));
    source = gpu::Buffer(ctx, loads * 16,
                         VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                         gpu::MemoryUsage::DeviceLocal);
    gpu::uploadBuffer(ctx, source, {reinterpret_cast<const std::uint8_t*>(values.data()), values.size() * sizeof(float)});
    const gpu::PipelineLayoutDesc layout{
        {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 4};
    for (const AccessForm form : kAccessForms) {
      const std::size_t i = formIndex(form);
      outputs[i] = gpu::Buffer(ctx, n * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                               gpu::MemoryUsage::DeviceLocal);
      const gpu::SpecializationConstant constant{0, static_cast<std::uint32_t>(i)};
      pipelines[i] = std::make_unique<gpu::ComputePipeline>(ctx, "access_probe_comp", gpu::engineShader("access_probe_comp"), layout,
                                                            std::span<const gpu::SpecializationConstant>(&constant, 1));
      graphs[i] = buildGraph(form);
    }
  }

  std::unique_ptr<graph::FrameGraph> buildGraph(AccessForm form) {
    auto g = std::make_unique<graph::FrameGraph>(context, 1);
    const graph::BufferHandle src = g->importBuffer("access_source", {&source});
    const graph::BufferHandle dst = g->importBuffer("access_output", {&outputs[formIndex(form)]});
    struct Probe {
      graph::BufferHandle dst;
    };
    const gpu::ComputePipeline& pipeline = *pipelines[formIndex(form)];
    const std::string name = form == AccessForm::NoLoads      ? "access_no_loads"
                             : form == AccessForm::TexelFetch ? "access_texel_fetch"
                                                              : "access_storage_load";
    g->addPass<Probe>(
        name, graph::PassKind::Compute,
        [&](graph::PassBuilder& b, Probe& d) {
          // Only the access the shader makes, so that the graph's barriers are its own.
          if (form == AccessForm::TexelFetch) b.read(src, graph::Access::SampledRead);
          if (form == AccessForm::StorageLoad) b.read(src, graph::Access::StorageRead);
          d.dst = b.write(dst, graph::Access::StorageWrite);
          b.sideEffect();
        },
        [this, src, &pipeline](const Probe& d, graph::PassContext& ctx) {
          const VkDescriptorSet set = ctx.descriptors().allocate(pipeline.setLayout());
          gpu::DescriptorWriter()
              .texelBuffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, ctx.texelView(src, VK_FORMAT_R32G32B32A32_SFLOAT))
              .buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ctx.buffer(src))
              .buffer(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ctx.buffer(d.dst))
              .update(ctx.device(), set);
          pipeline.bind(ctx.cmd());
          pipeline.bindSet(ctx.cmd(), set);
          const std::int32_t n = static_cast<std::int32_t>(count);
          pipeline.pushConstants(ctx.cmd(), n);
          const std::size_t invocations = (count + kOutputsPerInvocation - 1) / kOutputsPerInvocation;
          vkCmdDispatch(ctx.cmd(), static_cast<std::uint32_t>((invocations + 63) / 64), 1, 1);
        });
    g->compile();
    return g;
  }
};

AccessProbe::AccessProbe(gpu::Context& context, std::size_t count, std::span<const float> source)
    : impl_(std::make_unique<Impl>(context, count, source)) {}
AccessProbe::~AccessProbe() = default;

double AccessProbe::run(AccessForm form) {
  graph::FrameGraph& g = *impl_->graphs[formIndex(form)];
  g.beginFrame();
  g.execute();
  g.wait();
  return g.timings().passes.empty() ? 0 : g.timings().passes.front().gpu_ms;
}

std::vector<float> AccessProbe::result(AccessForm form) const {
  const std::vector<std::uint8_t> bytes = gpu::readbackBuffer(impl_->context, impl_->outputs[formIndex(form)]);
  std::vector<float> values(bytes.size() / sizeof(float));
  std::memcpy(values.data(), bytes.data(), values.size() * sizeof(float));
  return values;
}

std::size_t AccessProbe::count() const { return impl_->count; }

int runAccessBench(const AccessBenchOptions& o) {
  if (o.frames < 1) throw InputError("bench access", "--frames", "must be at least 1");
  gpu::ContextOptions context_options;
  context_options.device = o.device;
  gpu::Context context(context_options);
  std::vector<float> source(4 * (o.count + AccessProbe::kTaps - 1));
  for (std::size_t i = 0; i < source.size(); ++i) source[i] = static_cast<float>(i % 251);
  AccessProbe probe(context, o.count, source);
  const auto& device = context.deviceInfo();
  std::printf("%s\nmemory access forms: %zu output vec4s (%.1f MB stored), %d loads of 16 bytes per 2 outputs, %d frames "
              "each, alternating\n\n",
              machineLine(device.name, device.driver).c_str(), o.count, double(o.count) * 16 / 1e6,
              AccessProbe::kTaps + kOutputsPerInvocation - 1, o.frames);
  std::map<AccessForm, std::vector<double>> samples;
  for (int frame = -1; frame < o.frames; ++frame)
    for (const AccessForm form : kAccessForms) {
      const double ms = probe.run(form);
      if (frame >= 0) samples[form].push_back(ms);  // frame -1 warms caches and allocations
    }
  const double stores_only = median(samples[AccessForm::NoLoads]);
  const double loads = double(o.count) / kOutputsPerInvocation * (AccessProbe::kTaps + kOutputsPerInvocation - 1);
  nlohmann::json json;
  json["machine"] = machineJson(device.name, device.driver);
  json["count"] = o.count;
  json["frames"] = o.frames;
  std::printf("  %-24s %10s %16s %18s\n", "pass", "median ms", "ns per store", "ns per added load");
  for (const AccessForm form : kAccessForms) {
    const double ms = median(samples[form]);
    const double per_store = ms * 1e6 / double(o.count);
    const bool loads_form = form != AccessForm::NoLoads;
    const double per_load = loads_form ? (ms - stores_only) * 1e6 / loads : 0;
    char per_load_text[32] = "-";
    if (loads_form) std::snprintf(per_load_text, sizeof per_load_text, "%.3f", per_load);
    std::printf("  %-24s %10.3f %16.3f %18s\n", accessFormName(form), ms, per_store, per_load_text);
    json["forms"][accessFormName(form)] = {{"median_ms", ms}, {"ns_per_store", per_store}};
    if (loads_form) json["forms"][accessFormName(form)]["ns_per_added_load"] = per_load;
  }
  const double texel = median(samples[AccessForm::TexelFetch]), storage = median(samples[AccessForm::StorageLoad]);
  std::printf("\n  storage-buffer loads / texel fetches: %.2fx\n", texel > 0 ? storage / texel : 0.0);
  json["storage_over_texel"] = texel > 0 ? storage / texel : 0.0;
  if (stores_only == 0) std::printf("  (this device has no timestamps: times are 0)\n");
  writeJson(json, o.json_path);
  return 0;
}

}  // namespace sensable::bench
