#include "engine/visibility/visibility_engine.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <thread>

#include "engine/core/error.h"
#include "engine/core/parallel_for.h"
#include "engine/gpu/context.h"
#include "engine/gpu/descriptors.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/shader_registry.h"
#include "engine/graph/frame_graph.h"
#include "engine/render/scene.h"
#include "engine/visibility/screen_triangles.h"
#include "engine/visibility/tile_binning.h"
#include "engine/visibility/view_geometry.h"

namespace sensable::visibility {
namespace {

// Pass arguments: which tiles this dispatch takes.
struct RaysPush {
  std::int32_t first_tile;
};

constexpr std::size_t kRowsPerTile = 8;

// A host-visible buffer that grows by doubling; growing means new handles.
struct GrowingBuffer {
  gpu::Buffer buffer;
  VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  gpu::MemoryUsage memory = gpu::MemoryUsage::HostUpload;
  // Returns whether it had to grow to hold `bytes`.
  bool fit(gpu::Context& context, std::size_t bytes) {
    if (buffer.handle() != VK_NULL_HANDLE && bytes <= buffer.size()) return false;
    std::size_t size = std::max<std::size_t>(buffer.size(), 64 * 1024);
    while (size < bytes) size *= 2;
    if (size > context.limits().maxStorageBufferRange)
      throw InputError("visibility engine", "batch",
                       std::to_string(bytes) + " bytes of tiles or triangles for one batch exceed this device's storage-buffer range; use smaller batches");
    buffer = gpu::Buffer(context, size, usage, memory);
    return true;
  }
};

// A triangle soup (three corners per triangle) and what back-face culling needs.
struct Surface {
  std::vector<Eigen::Vector3f> corners;
  std::vector<signed char> winding;  // outwardWinding: empty for an open surface
  Eigen::AlignedBox3f box;
  explicit Surface(std::vector<Eigen::Vector3f> triangles) : corners(std::move(triangles)), winding(outwardWinding(corners)) {
    for (const Eigen::Vector3f& p : corners) box.extend(p);
  }
  // A closed surface shows a ray its front faces first: its back faces may be dropped,
  // which halves the rays' work on it, when all of it lies beyond the near plane. Cut
  // by that plane, it would be open there, and the back faces behind the cut count.
  bool cullsBackFaces(const Eigen::Isometry3f& cam_T_surface, double near_plane) const {
    if (winding.empty()) return false;
    for (int corner = 0; corner < 8; ++corner)
      if (!((cam_T_surface * box.corner(Eigen::AlignedBox3f::CornerType(corner))).z() > near_plane)) return false;
    return true;
  }
  // Whether triangle `t`, at camera-frame corners `c`, turns its back to the camera.
  bool facesAway(std::size_t t, const Eigen::Vector3f* c) const {
    return float(winding[t]) * (c[1] - c[0]).cross(c[2] - c[0]).dot(c[0]) >= 0;
  }
};

}  // namespace

// A batch, or part of one, as the host prepares it.
struct Staging {
  std::vector<ScreenTriangle> triangles;
  TileBatch batch;
  std::vector<std::array<double, 2>> cell_areas;  // of the inner and outer grids per candidate, in pixels
  double occluders = 0;                           // triangles, summed over the candidates

  void clear() {
    triangles.clear();
    batch.clear();
    cell_areas.clear();
    occluders = 0;
  }
  void append(const Staging& part) {
    appendBatch(part.batch, std::int32_t(triangles.size()), batch);
    triangles.insert(triangles.end(), part.triangles.begin(), part.triangles.end());
    cell_areas.insert(cell_areas.end(), part.cell_areas.begin(), part.cell_areas.end());
    occluders += part.occluders;
  }
};

struct VisibilityEngine::Impl {
  gpu::Context& context;
  VisibilityEngineConfig config;
  std::vector<Surface> objects;       // world frame
  std::vector<Surface> extra_models;  // model frame
  gpu::ComputePipeline pipeline;
  GrowingBuffer tiles, entries, screen_triangles, rows;  // rows: the pass's words, eight a tile
  std::unique_ptr<graph::FrameGraph> graph;
  double mean_occluders = 0;
  Staging staged;              // the batch, kept between calls
  std::vector<Staging> parts;  // its parts, staged on several cores

  Impl(gpu::Context& ctx, const render::Scene& scene, const VisibilityEngineConfig& c)
      : context(ctx),
        config(c),
        objects(surfaces(objectCorners(scene))),
        pipeline(ctx, "visibility_rays", gpu::engineShader("visibility_rays_comp"),
                 gpu::PipelineLayoutDesc{{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                          VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                                         sizeof(RaysPush)}) {
    if (c.samples < 64 || c.samples > 1 << 20)
      throw InputError("visibility engine", "samples", "expected 64 to 1048576 samples per candidate");
    rows.memory = gpu::MemoryUsage::HostReadback;
  }

  static std::vector<Surface> surfaces(std::vector<std::vector<Eigen::Vector3f>> soups) {
    std::vector<Surface> out;
    for (std::vector<Eigen::Vector3f>& soup : soups) out.emplace_back(std::move(soup));
    return out;
  }

  // Room for the staged batch; new buffers mean a new graph.
  void reserve() {
    bool grown = tiles.fit(context, staged.batch.tiles.size() * sizeof(GpuTile));
    grown = entries.fit(context, staged.batch.entries.size() * sizeof(std::int32_t)) || grown;
    grown = screen_triangles.fit(context, staged.triangles.size() * sizeof(ScreenTriangle)) || grown;
    grown = rows.fit(context, staged.batch.tiles.size() * kRowsPerTile * sizeof(std::uint32_t)) || grown;
    if (grown || !graph) buildGraph();
  }

  void buildGraph() {
    graph.reset();
    graph = std::make_unique<graph::FrameGraph>(context, 1);
    graph::FrameGraph& g = *graph;
    graph::ImportOptions host_read;
    host_read.host_reads_after_frame = true;
    const graph::BufferHandle tile_list = g.importBuffer("visibility_tiles", {&tiles.buffer});
    const graph::BufferHandle entry_list = g.importBuffer("visibility_entries", {&entries.buffer});
    const graph::BufferHandle tris = g.importBuffer("visibility_triangles", {&screen_triangles.buffer});
    const graph::BufferHandle out = g.importBuffer("visibility_rows", {&rows.buffer}, host_read);
    struct Rays {
      graph::BufferHandle tiles, entries, tris, out;
    };
    g.addPass<Rays>(
        "visibility_rays", graph::PassKind::Compute,
        [&](graph::PassBuilder& b, Rays& d) {
          d.tiles = b.read(tile_list, graph::Access::StorageRead);
          d.entries = b.read(entry_list, graph::Access::StorageRead);
          d.tris = b.read(tris, graph::Access::StorageRead);
          d.out = b.write(out, graph::Access::StorageWrite);
          b.sideEffect();
        },
        [this](const Rays& d, graph::PassContext& ctx) {
          const VkDescriptorSet set = ctx.descriptors().allocate(pipeline.setLayout());
          gpu::DescriptorWriter()
              .buffer(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ctx.buffer(d.tiles))
              .buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ctx.buffer(d.entries))
              .buffer(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ctx.buffer(d.tris))
              .buffer(3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ctx.buffer(d.out))
              .update(ctx.device(), set);
          pipeline.bind(ctx.cmd());
          pipeline.bindSet(ctx.cmd(), set);
          const std::size_t tile_count = staged.batch.tiles.size();
          const std::size_t most = context.limits().maxComputeWorkGroupCount[0];  // a workgroup per tile
          for (std::size_t first = 0; first < tile_count; first += most) {
            pipeline.pushConstants(ctx.cmd(), RaysPush{std::int32_t(first)});
            vkCmdDispatch(ctx.cmd(), std::uint32_t(std::min(most, tile_count - first)), 1, 1);
          }
        });
    g.compile();
  }

  // Appends the target's triangles, projected, and returns the bounds of their
  // projection on the guard-banded plane (empty when none is in front of the near plane).
  // Where the target's projection lies: on the guard-banded plane, and inside the image.
  struct TargetRegions {
    PlaneRegion plane, image;
  };

  // Appends the target's triangles, projected, and returns the bounds of their
  // projection (empty when none is in front of the near plane).
  TargetRegions stageTarget(const VisibilityQuery& query, const geometry::CameraModel& camera, const Eigen::Isometry3f& cam_T_world,
                            float& target_far, std::vector<ScreenTriangle>& staged_triangles) const {
    const Surface& surface = objects[std::size_t(query.target)];
    const bool cull = surface.cullsBackFaces(cam_T_world, query.near_plane);
    const std::size_t first = staged_triangles.size();
    const PlaneRegion image{0, 0, double(camera.width), double(camera.height)};
    PlaneRegion inside{1e30, 1e30, -1e30, -1e30};
    target_far = 0;
    Eigen::Vector3f t[3];
    for (std::size_t i = 0; i + 2 < surface.corners.size(); i += 3) {
      for (int k = 0; k < 3; ++k) t[k] = cam_T_world * surface.corners[i + k];
      if (cull && surface.facesAway(i / 3, t)) continue;
      if (appendScreenTriangles(t, camera, query.near_plane, query.far_plane, staged_triangles) == 0) continue;
      target_far = std::max({target_far, t[0].z(), t[1].z(), t[2].z()});
      const PlaneRegion part = projectedBoundsWithin(t, camera, query.near_plane, image);
      if (part.u1 >= part.u0)  // some of it is inside, if only a sliver
        inside = {std::min(inside.u0, part.u0), std::min(inside.v0, part.v0), std::max(inside.u1, part.u1), std::max(inside.v1, part.v1)};
    }
    target_far = std::min(target_far, float(query.far_plane));
    PlaneRegion bounds{1e30, 1e30, -1e30, -1e30};
    for (std::size_t i = first; i < staged_triangles.size(); ++i) {
      const auto& r = staged_triangles[i].rows;
      bounds = {std::min(bounds.u0, double(r[0][3])), std::min(bounds.v0, double(r[1][3])),
                std::max(bounds.u1, double(r[2][3])), std::max(bounds.v1, double(r[3][3]))};
    }
    return {intersection(bounds, extendedPlane(camera, query.guard_band)), inside};
  }

  // Appends a surface's triangles that may hide part of the target: in front of its far
  // side and projecting onto its region of the image.
  static void stageOccluders(const Surface& surface, const Eigen::Isometry3f& cam_T_surface, const VisibilityQuery& query,
                             const geometry::CameraModel& camera, float target_far, const PlaneRegion& region,
                             std::vector<ScreenTriangle>& staged_triangles) {
    const bool cull = surface.cullsBackFaces(cam_T_surface, query.near_plane);
    Eigen::Vector3f t[3];
    for (std::size_t i = 0; i + 2 < surface.corners.size(); i += 3) {
      for (int k = 0; k < 3; ++k) t[k] = cam_T_surface * surface.corners[i + k];
      if (cull && surface.facesAway(i / 3, t)) continue;
      const std::size_t before = staged_triangles.size();
      appendScreenTriangles(t, camera, query.near_plane, target_far, staged_triangles);
      const auto outside = [&](const ScreenTriangle& s) {
        return !(s.rows[0][3] < region.u1 && s.rows[2][3] > region.u0 && s.rows[1][3] < region.v1 && s.rows[3][3] > region.v0);
      };
      staged_triangles.erase(std::remove_if(staged_triangles.begin() + std::ptrdiff_t(before), staged_triangles.end(), outside),
                             staged_triangles.end());
    }
  }

  // Stages candidate `candidate` of the batch: its triangles, and its grids binned into tiles.
  void stage(const VisibilityQuery& query, const geometry::CameraModel& camera, const Viewpoint& view, int candidate, Staging& to) const {
    std::vector<ScreenTriangle>& staged_triangles = to.triangles;
    checkExtraModels(view, extra_models.size());  // refused even for a target behind the camera
    const Eigen::Isometry3f cam_T_world = view.cam_T_world.cast<float>();
    GridTriangles triangles;
    triangles.target_first = int(staged_triangles.size());
    float target_far = 0;
    const TargetRegions regions = stageTarget(query, camera, cam_T_world, target_far, staged_triangles);
    const PlaneRegion& plane = regions.plane;
    triangles.target_count = int(staged_triangles.size()) - triangles.target_first;
    triangles.occluder_first = int(staged_triangles.size());
    SampleGrid inner, outer;
    if (!plane.empty()) {
      const PlaneRegion& region = regions.image;
      inner = gridOver(region, config.samples, camera);
      const bool beyond_image = plane.u0 < 0 || plane.v0 < 0 || plane.u1 > camera.width || plane.v1 > camera.height;
      if (beyond_image) outer = gridOver(plane, config.samples, camera);
      if (!region.empty()) {  // occluders matter only inside the image
        for (std::size_t j = 0; j < objects.size(); ++j)
          if (j != std::size_t(query.target)) stageOccluders(objects[j], cam_T_world, query, camera, target_far, region, staged_triangles);
        for (const ExtraInstance& instance : view.extra)
          stageOccluders(extra_models[std::size_t(instance.model)], cam_T_world * instance.world_T_model.cast<float>(), query, camera,
                         target_far, region, staged_triangles);
      }
    }
    triangles.occluder_count = int(staged_triangles.size()) - triangles.occluder_first;
    to.occluders += triangles.occluder_count;
    triangles.all = staged_triangles;
    to.batch.counted.push_back({});
    binGrid(candidate, 0, inner, triangles, camera, query.far_plane, to.batch);
    triangles.occluder_count = 0;  // the outer grid lies outside the image
    binGrid(candidate, 1, outer, triangles, camera, query.far_plane, to.batch);
    to.cell_areas.push_back({inner.du * inner.dv, outer.du * outer.dv});
  }

  // Stages the batch: split over the cores in runs of candidates when it is large
  // enough to pay for the threads, then joined in order. The staging is the same
  // either way.
  void stageAll(const VisibilityQuery& query, std::span<const Viewpoint> viewpoints) {
    const geometry::CameraModel camera = query.scaledCamera();
    staged.clear();
    constexpr std::size_t kPerPart = 64;
    const std::size_t count = std::clamp<std::size_t>(viewpoints.size() / kPerPart, 1, std::max(1u, std::thread::hardware_concurrency()));
    if (count == 1) {
      for (std::size_t i = 0; i < viewpoints.size(); ++i) stage(query, camera, viewpoints[i], int(i), staged);
      return;
    }
    parts.resize(count);
    parallelFor(count, [&](std::size_t p) {
      parts[p].clear();
      for (std::size_t i = viewpoints.size() * p / count; i < viewpoints.size() * (p + 1) / count; ++i)
        stage(query, camera, viewpoints[i], int(i), parts[p]);
    });
    for (const Staging& part : parts) staged.append(part);
  }
};

VisibilityEngine::VisibilityEngine(gpu::Context& context, const render::Scene& scene, const VisibilityEngineConfig& config)
    : impl_(std::make_unique<Impl>(context, scene, config)) {}
VisibilityEngine::~VisibilityEngine() = default;

int VisibilityEngine::addExtraModel(const render::Model& model) {
  impl_->extra_models.emplace_back(model.trianglePositions());
  return int(impl_->extra_models.size()) - 1;
}

std::vector<ViewVisibility> VisibilityEngine::evaluate(const VisibilityQuery& query, std::span<const Viewpoint> viewpoints) {
  Impl& m = *impl_;
  query.validate(viewpoints.size(), m.objects.size());
  if (viewpoints.size() > kMaxBatch)
    throw InputError("visibility query", "viewpoints", std::to_string(viewpoints.size()) + " in one batch; at most " +
                                                          std::to_string(kMaxBatch));
  m.stageAll(query, viewpoints);
  m.mean_occluders = m.staged.occluders / double(viewpoints.size());
  m.reserve();
  m.graph->beginFrame();
  const Staging& s = m.staged;
  std::memcpy(m.tiles.buffer.mapped(), s.batch.tiles.data(), s.batch.tiles.size() * sizeof(GpuTile));
  std::memcpy(m.entries.buffer.mapped(), s.batch.entries.data(), s.batch.entries.size() * sizeof(std::int32_t));
  std::memcpy(m.screen_triangles.buffer.mapped(), s.triangles.data(), s.triangles.size() * sizeof(ScreenTriangle));
  m.graph->execute();
  m.graph->wait();
  const std::vector<CellCounts> counts = totalCounts(s.batch, reinterpret_cast<const std::uint32_t*>(m.rows.buffer.mapped()));
  std::vector<ViewVisibility> results(viewpoints.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    const double inside = double(counts[i][0]) * s.cell_areas[i][0], outside = double(counts[i][2]) * s.cell_areas[i][1];
    results[i].target_pixels = inside;
    if (counts[i][0] > 0) {
      results[i].in_image = inside / (inside + outside);
      results[i].unoccluded = double(counts[i][1]) / double(counts[i][0]);
    }
  }
  return results;
}

const graph::FrameTimings& VisibilityEngine::timings() const { return impl_->graph->timings(); }
double VisibilityEngine::meanOccluders() const { return impl_->mean_occluders; }

}  // namespace sensable::visibility
