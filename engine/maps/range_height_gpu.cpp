#include "engine/maps/range_height_gpu.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "engine/core/error.h"
#include "engine/geometry/ground_plane.h"
#include "engine/gpu/context.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/shader_registry.h"
#include "engine/graph/frame_graph.h"
#include "engine/graph/storage_binding.h"

namespace sensable::maps {
namespace {

struct ScatterPush {
  float sensor_to_world[16];  // column-major
  float intrinsics[4];
  float grid[4];
  std::int32_t sizes[4];
  float range[2];
};
struct MedianPush {
  std::int32_t rows, cols;
};
static_assert(sizeof(ScatterPush) == 120);

constexpr VkDescriptorType kStorage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;

}  // namespace

struct GpuRangeHeightMap::Impl {
  gpu::Context& context;
  GridGeometry grid;
  geometry::CameraModel camera;
  RangeHeightOptions options;
  std::unique_ptr<gpu::ComputePipeline> scatter, median;
  gpu::Buffer depth, cells, heights;
  std::unique_ptr<graph::FrameGraph> graph;
  ScatterPush push{};

  Impl(gpu::Context& ctx, const GridGeometry& g, const geometry::CameraModel& cam, const RangeHeightOptions& o)
      : context(ctx), grid(g), camera(cam), options(o) {
    RangeHeightMap::validate(g, o);
    camera.validate("range sensor");
    scatter = std::make_unique<gpu::ComputePipeline>(ctx, "range_height_scatter_comp", gpu::engineShader("range_height_scatter_comp"),
                                                     gpu::PipelineLayoutDesc{{kStorage, kStorage}, sizeof(ScatterPush)});
    const gpu::SpecializationConstant radius{0, std::uint32_t(o.median_radius)};
    median = std::make_unique<gpu::ComputePipeline>(ctx, "range_height_median_comp", gpu::engineShader("range_height_median_comp"),
                                                    gpu::PipelineLayoutDesc{{kStorage, kStorage}, sizeof(MedianPush)},
                                                    std::span<const gpu::SpecializationConstant>(&radius, 1));
    const VkDeviceSize pixels = VkDeviceSize(cam.width) * VkDeviceSize(cam.height), count = VkDeviceSize(g.rows) * VkDeviceSize(g.cols);
    depth = gpu::Buffer(ctx, pixels * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::HostUpload);
    cells = gpu::Buffer(ctx, count * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::HostUpload);
    heights = gpu::Buffer(ctx, count * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::HostReadback);
    std::memset(cells.mapped(), 0, count * 4);
    std::memset(heights.mapped(), 0xFF, count * 4);  // NaN: nothing added yet
    buildGraph();
  }

  void buildGraph() {
    graph = std::make_unique<graph::FrameGraph>(context, 1);
    graph::FrameGraph& g = *graph;
    const graph::BufferHandle in = g.importBuffer("range_depth", {&depth});
    const graph::BufferHandle cell = g.importBuffer("range_cells", {&cells});
    graph::ImportOptions host_read;
    host_read.host_reads_after_frame = true;
    const graph::BufferHandle out = g.importBuffer("range_heights", {&heights}, host_read);
    struct Scattered {
      graph::BufferHandle in, cells;
    };
    const Scattered& scattered = g.addPass<Scattered>(
        "range_height_scatter", graph::PassKind::Compute,
        [&](graph::PassBuilder& b, Scattered& d) {
          d.in = b.read(in, graph::Access::StorageRead);
          d.cells = b.write(cell, graph::Access::StorageReadWrite);
        },
        [this](const Scattered& d, graph::PassContext& ctx) {
          graph::bindStorageBuffers(ctx, *scatter, {d.in, d.cells});
          scatter->pushConstants(ctx.cmd(), push);
          vkCmdDispatch(ctx.cmd(), std::uint32_t((camera.width * camera.height + 63) / 64), 1, 1);
        });
    struct Filtered {
      graph::BufferHandle cells, out;
    };
    g.addPass<Filtered>(
        "range_height_median", graph::PassKind::Compute,
        [&](graph::PassBuilder& b, Filtered& d) {
          d.cells = b.read(scattered.cells, graph::Access::StorageRead);
          d.out = b.write(out, graph::Access::StorageWrite);
          b.sideEffect();  // read back by the host
        },
        [this](const Filtered& d, graph::PassContext& ctx) {
          graph::bindStorageBuffers(ctx, *median, {d.cells, d.out});
          const MedianPush p{grid.rows, grid.cols};
          median->pushConstants(ctx.cmd(), p);
          vkCmdDispatch(ctx.cmd(), std::uint32_t((grid.cols + 7) / 8), std::uint32_t((grid.rows + 7) / 8), 1);
        });
    g.compile();
  }

};

GpuRangeHeightMap::GpuRangeHeightMap(gpu::Context& context, const GridGeometry& grid, const geometry::CameraModel& camera,
                                     RangeHeightOptions options)
    : impl_(std::make_unique<Impl>(context, grid, camera, options)) {}
GpuRangeHeightMap::~GpuRangeHeightMap() = default;

void GpuRangeHeightMap::add(const DepthImage& depth, const Eigen::Isometry3d& sensor_to_world) {
  Impl& m = *impl_;
  geometry::validatePose(sensor_to_world, "range sensor");
  if (depth.width != m.camera.width || depth.height != m.camera.height ||
      depth.depth.size() != std::size_t(depth.width) * std::size_t(depth.height))
    throw InputError("range sensor", "depth image", std::to_string(depth.width) + "x" + std::to_string(depth.height) + " with " +
                                                        std::to_string(depth.depth.size()) + " values, the camera is " +
                                                        std::to_string(m.camera.width) + "x" + std::to_string(m.camera.height));
  const Eigen::Matrix4f pose = sensor_to_world.matrix().cast<float>();
  std::memcpy(m.push.sensor_to_world, pose.data(), sizeof m.push.sensor_to_world);  // Eigen is column-major, as GLSL
  m.push.intrinsics[0] = float(m.camera.fx), m.push.intrinsics[1] = float(m.camera.fy);
  m.push.intrinsics[2] = float(m.camera.cx), m.push.intrinsics[3] = float(m.camera.cy);
  m.push.grid[0] = float(m.grid.origin.x()), m.push.grid[1] = float(m.grid.origin.y()), m.push.grid[2] = float(m.grid.resolution);
  m.push.sizes[0] = m.camera.width, m.push.sizes[1] = m.camera.height, m.push.sizes[2] = m.grid.rows, m.push.sizes[3] = m.grid.cols;
  m.push.range[0] = float(m.options.min_range), m.push.range[1] = float(m.options.max_range);
  m.graph->beginFrame();
  std::memcpy(m.depth.mapped(), depth.depth.data(), depth.depth.size() * 4);
  m.graph->execute();
  m.graph->wait();
}

GridMap GpuRangeHeightMap::heights() const {
  const Impl& m = *impl_;
  GridMap out(m.grid.resolution, m.grid.origin, m.grid.rows, m.grid.cols);
  GridMap::Layer& h = out.add(kHeight, std::numeric_limits<float>::quiet_NaN());
  const auto* values = reinterpret_cast<const float*>(m.heights.mapped());
  for (int r = 0; r < m.grid.rows; ++r)
    for (int c = 0; c < m.grid.cols; ++c) h(r, c) = values[std::size_t(r) * std::size_t(m.grid.cols) + std::size_t(c)];
  return out;
}

void GpuRangeHeightMap::reset() {
  impl_->graph->waitAll();
  std::memset(impl_->cells.mapped(), 0, impl_->cells.size());
  std::memset(impl_->heights.mapped(), 0xFF, impl_->heights.size());  // NaN until the next add()
}

const graph::FrameTimings& GpuRangeHeightMap::timings() const { return impl_->graph->timings(); }

}  // namespace sensable::maps
