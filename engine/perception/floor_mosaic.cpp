#include "engine/perception/floor_mosaic.h"

#include <cstring>
#include <string>

#include "engine/core/error.h"
#include "engine/geometry/ground_plane.h"
#include "engine/gpu/context.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/shader_registry.h"
#include "engine/graph/frame_graph.h"
#include "engine/graph/storage_binding.h"

namespace sensable::perception {
namespace {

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
  int stride;
  Eigen::Matrix3d cell_to_pixel = Eigen::Matrix3d::Identity();
  WarpPush push{};
  std::unique_ptr<gpu::ComputePipeline> warp;
  gpu::Buffer frame, mosaic, seen;
  std::unique_ptr<graph::FrameGraph> graph;

  Impl(gpu::Context& ctx, const maps::GridGeometry& f, const geometry::CameraModel& cam)
      : context(ctx), floor(f), camera(cam), stride((cam.width + 3) / 4 * 4) {
    camera.validate("floor mosaic camera");
    if (f.rows <= 0 || f.cols <= 0 || f.cols % 4 != 0 || !(f.resolution > 0))
      throw InputError("floor mosaic", "floor grid", std::to_string(f.cols) + " columns: needs a positive multiple of 4");
    if (cam.width < 2 || cam.height < 2) throw InputError("floor mosaic camera", "size", "must be at least 2x2");
    warp = std::make_unique<gpu::ComputePipeline>(ctx, "floor_warp", gpu::engineShader("floor_warp_comp"),
                                                  gpu::PipelineLayoutDesc{{kStorage, kStorage, kStorage}, sizeof(WarpPush)});
    const VkDeviceSize cells = VkDeviceSize(f.rows) * VkDeviceSize(f.cols);
    frame = gpu::Buffer(ctx, VkDeviceSize(stride) * VkDeviceSize(cam.height), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                        gpu::MemoryUsage::HostUpload);
    mosaic = gpu::Buffer(ctx, cells, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::HostReadback);
    seen = gpu::Buffer(ctx, cells, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::HostReadback);
    std::memset(mosaic.mapped(), 0, cells);
    std::memset(seen.mapped(), 0, cells);
    buildGraph();
  }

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
    g.addPass<Warped>(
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
          vkCmdDispatch(ctx.cmd(), std::uint32_t((floor.rows * floor.cols / 4 + 63) / 64), 1, 1);
        });
    g.compile();
  }
};

FloorMosaic::FloorMosaic(gpu::Context& context, const maps::GridGeometry& floor, const geometry::CameraModel& camera)
    : impl_(std::make_unique<Impl>(context, floor, camera)) {}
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
const Eigen::Matrix3d& FloorMosaic::cellToPixel() const { return impl_->cell_to_pixel; }
const graph::FrameTimings& FloorMosaic::timings() const { return impl_->graph->timings(); }

}  // namespace sensable::perception
