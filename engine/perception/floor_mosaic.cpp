#include "engine/perception/floor_mosaic.h"

#include <cstring>
#include <vector>
#include <string>

#include "engine/core/error.h"
#include "engine/geometry/ground_plane.h"
#include "engine/gpu/context.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/shader_registry.h"
#include "engine/graph/frame_graph.h"
#include "engine/graph/storage_binding.h"
#include "engine/perception/morphology_pipeline.h"

namespace sensable::perception {
namespace {

struct ObstaclePush {
  std::int32_t words;
  std::uint32_t floor_low, floor_high;
};
struct WarpPush {
  float cell_to_pixel[3][4];  // rows, padded
  std::int32_t width, height, stride, cols, rows;
};
static_assert(sizeof(WarpPush) == 68);

constexpr VkDescriptorType kStorage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;

}  // namespace

struct FloorMosaic::Impl {
  gpu::Context& context;
  maps::GridGeometry floor;
  geometry::CameraModel camera;
  FloorObstacleOptions options;
  int stride;
  Eigen::Matrix3d cell_to_pixel = Eigen::Matrix3d::Identity();
  WarpPush push{};
  std::unique_ptr<gpu::ComputePipeline> warp, classify;
  std::vector<std::unique_ptr<gpu::ComputePipeline>> opening;  // erode, dilate
  gpu::Buffer frame, mosaic, seen, scratch_a, scratch_b, obstacles;
  std::unique_ptr<graph::FrameGraph> graph;

  Impl(gpu::Context& ctx, const maps::GridGeometry& f, const geometry::CameraModel& cam, const FloorObstacleOptions& o)
      : context(ctx), floor(f), camera(cam), options(o), stride((cam.width + 3) / 4 * 4) {
    if (o.floor_low > o.floor_high) throw InputError("floor mosaic", "floor range", "needs floor_low <= floor_high");
    if (o.open_radius < 0 || o.open_radius > 4) throw InputError("floor mosaic", "open_radius", "must be in [0, 4]");
    camera.validate("floor mosaic camera");
    if (f.rows <= 0 || f.cols <= 0 || f.cols % 4 != 0 || !(f.resolution > 0))
      throw InputError("floor mosaic", "floor grid", std::to_string(f.cols) + " columns: needs a positive multiple of 4");
    if (cam.width < 2 || cam.height < 2) throw InputError("floor mosaic camera", "size", "must be at least 2x2");
    warp = std::make_unique<gpu::ComputePipeline>(ctx, "floor_warp", gpu::engineShader("floor_warp_comp"),
                                                  gpu::PipelineLayoutDesc{{kStorage, kStorage, kStorage}, sizeof(WarpPush)});
    classify = std::make_unique<gpu::ComputePipeline>(ctx, "floor_obstacles", gpu::engineShader("floor_obstacles_comp"),
                                                      gpu::PipelineLayoutDesc{{kStorage, kStorage, kStorage}, sizeof(ObstaclePush)});
    if (o.open_radius > 0)
      for (const bool dilate : {false, true})
        opening.push_back(makeMorphologyPipeline(ctx, dilate ? "floor_open_dilate" : "floor_open_erode", o.open_radius, dilate));
    const VkDeviceSize cells = VkDeviceSize(f.rows) * VkDeviceSize(f.cols);
    scratch_a = gpu::Buffer(ctx, cells, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::DeviceLocal);
    scratch_b = gpu::Buffer(ctx, cells, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::DeviceLocal);
    obstacles = gpu::Buffer(ctx, cells, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::HostReadback);
    std::memset(obstacles.mapped(), 0, cells);
    frame = gpu::Buffer(ctx, VkDeviceSize(stride) * VkDeviceSize(cam.height), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                        gpu::MemoryUsage::HostUpload);
    mosaic = gpu::Buffer(ctx, cells, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::HostReadback);
    seen = gpu::Buffer(ctx, cells, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::HostReadback);
    std::memset(mosaic.mapped(), 0, cells);
    std::memset(seen.mapped(), 0, cells);
    buildGraph();
  }

  std::uint32_t groups() const { return std::uint32_t((floor.rows * floor.cols / 4 + 63) / 64); }

  void buildGraph() {
    graph = std::make_unique<graph::FrameGraph>(context, 1);
    graph::FrameGraph& g = *graph;
    graph::ImportOptions host_read;
    host_read.host_reads_after_frame = true;
    const graph::BufferHandle in = g.importBuffer("floor_frame", {&frame});
    const graph::BufferHandle image = g.importBuffer("floor_mosaic", {&mosaic}, host_read);
    const graph::BufferHandle covered = g.importBuffer("floor_seen", {&seen}, host_read);
    struct Warped {
      graph::BufferHandle in, image, covered;
    };
    const Warped& warped = g.addPass<Warped>(
        "floor_warp", graph::PassKind::Compute,
        [&](graph::PassBuilder& b, Warped& d) {
          d.in = b.read(in, graph::Access::StorageRead);
          d.image = b.write(image, graph::Access::StorageReadWrite);
          d.covered = b.write(covered, graph::Access::StorageReadWrite);
          b.sideEffect();
        },
        [this](const Warped& d, graph::PassContext& ctx) {
          graph::bindStorageBuffers(ctx, *warp, {d.in, d.image, d.covered});
          warp->pushConstants(ctx.cmd(), push);
          vkCmdDispatch(ctx.cmd(), groups(), 1, 1);
        });
    // Obstacles: classify, then open; the last step writes the host-visible result.
    const graph::BufferHandle result = g.importBuffer("floor_obstacles", {&obstacles}, host_read);
    graph::BufferHandle scratch[2] = {g.importBuffer("floor_obstacles_a", {&scratch_a}), g.importBuffer("floor_obstacles_b", {&scratch_b})};
    struct Step {
      graph::BufferHandle image, covered, from, to;
    };
    const Step& classified = g.addPass<Step>(
        "floor_obstacles", graph::PassKind::Compute,
        [&](graph::PassBuilder& b, Step& d) {
          d.image = b.read(warped.image, graph::Access::StorageRead);
          d.covered = b.read(warped.covered, graph::Access::StorageRead);
          d.to = b.write(opening.empty() ? result : scratch[0], graph::Access::StorageWrite);
          if (opening.empty()) b.sideEffect();
        },
        [this](const Step& d, graph::PassContext& ctx) {
          graph::bindStorageBuffers(ctx, *classify, {d.image, d.covered, d.to});
          const ObstaclePush p{floor.rows * floor.cols / 4, options.floor_low, options.floor_high};
          classify->pushConstants(ctx.cmd(), p);
          vkCmdDispatch(ctx.cmd(), groups(), 1, 1);
        });
    graph::BufferHandle current = classified.to;
    for (std::size_t i = 0; i < opening.size(); ++i) {
      const bool last = i + 1 == opening.size();
      const gpu::ComputePipeline& pipe = *opening[i];
      const Step& step = g.addPass<Step>(
          pipe.name(), graph::PassKind::Compute,
          [&](graph::PassBuilder& b, Step& d) {
            d.from = b.read(current, graph::Access::StorageRead);
            d.to = b.write(last ? result : scratch[1], graph::Access::StorageWrite);
            if (last) b.sideEffect();
          },
          [this, &pipe](const Step& d, graph::PassContext& ctx) {
            graph::bindStorageBuffers(ctx, pipe, {d.from, d.to});
            const MorphologyPush p{floor.cols, floor.rows};
            pipe.pushConstants(ctx.cmd(), p);
            vkCmdDispatch(ctx.cmd(), groups(), 1, 1);
          });
      current = step.to;
    }
    g.compile();
  }
};

FloorMosaic::FloorMosaic(gpu::Context& context, const maps::GridGeometry& floor, const geometry::CameraModel& camera,
                         FloorObstacleOptions obstacles)
    : impl_(std::make_unique<Impl>(context, floor, camera, obstacles)) {}
FloorMosaic::~FloorMosaic() = default;

void FloorMosaic::add(std::span<const std::uint8_t> gray, const Eigen::Isometry3d& world_to_camera) {
  Impl& m = *impl_;
  const std::size_t expected = std::size_t(m.camera.width) * std::size_t(m.camera.height);
  if (gray.size() != expected)
    throw InputError("floor mosaic", "frame", "expected " + std::to_string(expected) + " bytes (" + std::to_string(m.camera.width) +
                                                  "x" + std::to_string(m.camera.height) + " gray), got " + std::to_string(gray.size()));
  const geometry::GroundPlane plane(m.camera, world_to_camera);
  // Mosaic cell (col, row) -> floor point at the cell's centre -> camera pixel.
  Eigen::Matrix3d cell_to_floor;
  const double r = m.floor.resolution;
  cell_to_floor << r, 0, m.floor.origin.x() + r / 2, 0, r, m.floor.origin.y() + r / 2, 0, 0, 1;
  m.cell_to_pixel = plane.homography() * cell_to_floor;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.push.cell_to_pixel[i][j] = float(m.cell_to_pixel(i, j));
  m.push.width = m.camera.width, m.push.height = m.camera.height, m.push.stride = m.stride;
  m.push.cols = m.floor.cols, m.push.rows = m.floor.rows;
  m.graph->beginFrame();
  for (int y = 0; y < m.camera.height; ++y)
    std::memcpy(m.frame.mapped() + std::size_t(y) * std::size_t(m.stride), gray.data() + std::size_t(y) * std::size_t(m.camera.width),
                std::size_t(m.camera.width));
  m.graph->execute();
  m.graph->wait();
}

MaskView FloorMosaic::image() const { return {impl_->mosaic.mapped(), impl_->floor.cols, impl_->floor.rows, std::size_t(impl_->floor.cols)}; }
MaskView FloorMosaic::seen() const { return {impl_->seen.mapped(), impl_->floor.cols, impl_->floor.rows, std::size_t(impl_->floor.cols)}; }
MaskView FloorMosaic::obstacles() const {
  return {impl_->obstacles.mapped(), impl_->floor.cols, impl_->floor.rows, std::size_t(impl_->floor.cols)};
}

maps::GridMap FloorMosaic::occupancyMap() const {
  const maps::GridGeometry& f = impl_->floor;
  maps::GridMap map(f.resolution, f.origin, f.rows, f.cols);
  maps::GridMap::Layer& occupancy = map.add(maps::kOccupancy, 0.0f);
  map.add(maps::kHeight, 0.0f);
  const std::uint8_t* cells = impl_->obstacles.mapped();
  for (int r = 0; r < f.rows; ++r)
    for (int c = 0; c < f.cols; ++c) occupancy(r, c) = cells[std::size_t(r) * std::size_t(f.cols) + std::size_t(c)] ? 1.0f : 0.0f;
  return map;
}

const Eigen::Matrix3d& FloorMosaic::cellToPixel() const { return impl_->cell_to_pixel; }
const graph::FrameTimings& FloorMosaic::timings() const { return impl_->graph->timings(); }

}  // namespace sensable::perception
