#include "engine/visibility/visibility_engine.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include "engine/core/error.h"
#include "engine/gpu/context.h"
#include "engine/gpu/descriptors.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/shader_registry.h"
#include "engine/graph/frame_graph.h"
#include "engine/render/scene.h"
#include "engine/visibility/view_geometry.h"

namespace sensable::visibility {
namespace {

// visibility_rays.comp's Candidate, std430.
struct GpuCandidate {
  float intrinsics[4];
  float inner[4];  // first cell's corner u, v; cell width and height
  float outer[4];
  std::int32_t size[4];  // inner cells across and down, outer cells across and down
  std::int32_t triangles[4];
  float range[4];  // near, far, image width and height
};
static_assert(sizeof(GpuCandidate) == 96);

struct Corner {
  float xyz[4];
};

struct SampleGrid {
  double u0 = 0, v0 = 0, du = 1, dv = 1;  // the first cell's corner, the cells' size
  int nx = 0, ny = 0;
};

// About `samples` cells over `region` (framebuffer coordinates), one sample each, whose
// edges fall on the image's borders (width / du and height / dv are whole numbers).
SampleGrid gridOver(const PlaneRegion& region, int samples, const geometry::CameraModel& camera) {
  SampleGrid grid;
  if (region.empty()) return grid;
  const double step = std::sqrt((region.u1 - region.u0) * (region.v1 - region.v0) / samples);
  grid.du = camera.width / std::max(1.0, std::round(camera.width / step));
  grid.dv = camera.height / std::max(1.0, std::round(camera.height / step));
  // Cell indices of the region's edges; the tolerance keeps an edge on a cell boundary
  // (the image's border) from opening a cell beyond it.
  constexpr double kOnBoundary = 1e-9;
  const double i0 = std::floor(region.u0 / grid.du + kOnBoundary), j0 = std::floor(region.v0 / grid.dv + kOnBoundary);
  grid.nx = std::max(1, int(std::ceil(region.u1 / grid.du - kOnBoundary) - i0));
  grid.ny = std::max(1, int(std::ceil(region.v1 / grid.dv - kOnBoundary) - j0));
  grid.u0 = i0 * grid.du;
  grid.v0 = j0 * grid.dv;
  return grid;
}

// Whether an occluder triangle (camera frame) can hide part of the target: in front of
// the near plane in part, nearer than the target's far side, and projecting onto the
// target's region.
bool mayOcclude(const Eigen::Vector3f* t, const geometry::CameraModel& camera, double near_plane, double target_far,
                const PlaneRegion& region) {
  const float z_min = std::min({t[0].z(), t[1].z(), t[2].z()});
  const float z_max = std::max({t[0].z(), t[1].z(), t[2].z()});
  if (!(z_max > near_plane) || !(z_min < target_far)) return false;
  if (!(z_min > near_plane)) return true;  // crosses the near plane: its projection is unbounded
  const PlaneRegion all{-1e30, -1e30, 1e30, 1e30};
  const PlaneRegion own = projectedRegion(std::span(t, 3), camera, near_plane, all);
  return own.u0 < region.u1 && own.u1 > region.u0 && own.v0 < region.v1 && own.v1 > region.v0;
}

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

struct VisibilityEngine::Impl {
  gpu::Context& context;
  VisibilityEngineConfig config;
  std::vector<Surface> objects;       // world frame
  std::vector<Surface> extra_models;  // model frame
  gpu::ComputePipeline pipeline;
  gpu::Buffer candidates, tiles, corners, counts;
  std::size_t tile_capacity = 0, corner_capacity = 0;
  std::unique_ptr<graph::FrameGraph> graph;
  double mean_occluders = 0;
  // Staging, kept between calls.
  std::vector<GpuCandidate> staged;
  std::vector<std::array<std::int32_t, 4>> staged_tiles;
  std::vector<Corner> staged_corners;
  std::vector<std::array<double, 2>> cell_areas;  // of the inner and outer grids per candidate, in pixels

  Impl(gpu::Context& ctx, const render::Scene& scene, const VisibilityEngineConfig& c)
      : context(ctx),
        config(c),
        objects(surfaces(objectCorners(scene))),
        pipeline(ctx, "visibility_rays", gpu::engineShader("visibility_rays_comp"),
                 gpu::PipelineLayoutDesc{{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                          VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                                         sizeof(std::int32_t)}) {
    if (c.samples < 64 || c.samples > 1 << 20)
      throw InputError("visibility engine", "samples", "expected 64 to 1048576 samples per candidate");
    candidates = gpu::Buffer(ctx, kMaxBatch * sizeof(GpuCandidate), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::HostUpload);
    counts = gpu::Buffer(ctx, kMaxBatch * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::HostReadback);
    reserve(1024, 3 * 4096);
  }

  static std::vector<Surface> surfaces(std::vector<std::vector<Eigen::Vector3f>> soups) {
    std::vector<Surface> out;
    for (std::vector<Eigen::Vector3f>& soup : soups) out.emplace_back(std::move(soup));
    return out;
  }

  // Room for `tile_count` tiles and `corner_count` corners; new buffers mean a new graph.
  void reserve(std::size_t tile_count, std::size_t corner_count) {
    if (tile_count <= tile_capacity && corner_count <= corner_capacity) return;
    auto grown = [](std::size_t capacity, std::size_t needed) {
      capacity = std::max<std::size_t>(capacity, 1024);
      while (capacity < needed) capacity *= 2;
      return capacity;
    };
    const std::size_t new_corners = grown(corner_capacity, corner_count);
    if (new_corners > context.limits().maxTexelBufferElements)
      throw InputError("visibility engine", "batch",
                       std::to_string(corner_count / 3) + " triangles for one batch exceed this device's texel-buffer limit; use smaller batches");
    graph.reset();
    if (tile_count > tile_capacity) {
      tile_capacity = grown(tile_capacity, tile_count);
      tiles = gpu::Buffer(context, tile_capacity * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::HostUpload);
    }
    if (corner_count > corner_capacity) {
      corner_capacity = new_corners;
      corners = gpu::Buffer(context, corner_capacity * sizeof(Corner), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, gpu::MemoryUsage::HostUpload);
    }
    buildGraph();
  }

  void buildGraph() {
    graph = std::make_unique<graph::FrameGraph>(context, 1);
    graph::FrameGraph& g = *graph;
    graph::ImportOptions host_read;
    host_read.host_reads_after_frame = true;
    const graph::BufferHandle in = g.importBuffer("visibility_candidates", {&candidates});
    const graph::BufferHandle tile_list = g.importBuffer("visibility_tiles", {&tiles});
    const graph::BufferHandle tris = g.importBuffer("visibility_triangles", {&corners});
    const graph::BufferHandle out = g.importBuffer("visibility_counts", {&counts}, host_read);
    struct Rays {
      graph::BufferHandle in, tiles, tris, out;
    };
    g.addPass<Rays>(
        "visibility_rays", graph::PassKind::Compute,
        [&](graph::PassBuilder& b, Rays& d) {
          d.in = b.read(in, graph::Access::StorageRead);
          d.tiles = b.read(tile_list, graph::Access::StorageRead);
          d.tris = b.read(tris, graph::Access::SampledRead);
          d.out = b.write(out, graph::Access::StorageReadWrite);  // atomics, from the host's zeros
          b.sideEffect();
        },
        [this](const Rays& d, graph::PassContext& ctx) {
          const VkDescriptorSet set = ctx.descriptors().allocate(pipeline.setLayout());
          gpu::DescriptorWriter()
              .buffer(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ctx.buffer(d.in))
              .buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ctx.buffer(d.tiles))
              .texelBuffer(2, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, ctx.texelView(d.tris, VK_FORMAT_R32G32B32A32_SFLOAT))
              .buffer(3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ctx.buffer(d.out))
              .update(ctx.device(), set);
          pipeline.bind(ctx.cmd());
          pipeline.bindSet(ctx.cmd(), set);
          const std::size_t most = context.limits().maxComputeWorkGroupCount[0];
          for (std::size_t first = 0; first < staged_tiles.size(); first += most) {
            pipeline.pushConstants(ctx.cmd(), std::int32_t(first));
            vkCmdDispatch(ctx.cmd(), std::uint32_t(std::min(most, staged_tiles.size() - first)), 1, 1);
          }
        });
    g.compile();
  }

  // The 8 x 8 tiles of a candidate's grid.
  void tileGrid(std::int32_t candidate, std::int32_t which, const SampleGrid& grid) {
    for (int y = 0; y < grid.ny; y += 8)
      for (int x = 0; x < grid.nx; x += 8) staged_tiles.push_back({candidate, which, x, y});
  }

  void appendCorners(const Eigen::Vector3f* t) {
    for (int k = 0; k < 3; ++k) staged_corners.push_back({{t[k].x(), t[k].y(), t[k].z(), 0}});
  }

  // Fills one candidate's record and its triangles (camera frame) into the staging.
  void stage(const VisibilityQuery& query, const geometry::CameraModel& camera, const Viewpoint& view) {
    checkExtraModels(view, extra_models.size());  // refused even for a target behind the camera
    const Eigen::Isometry3f cam_T_world = view.cam_T_world.cast<float>();
    const Surface& target_surface = objects[std::size_t(query.target)];
    std::vector<Eigen::Vector3f> target(target_surface.corners.size());
    for (std::size_t i = 0; i < target.size(); ++i) target[i] = cam_T_world * target_surface.corners[i];
    GpuCandidate record{};
    record.intrinsics[0] = float(camera.fx), record.intrinsics[1] = float(camera.fy);
    record.intrinsics[2] = float(camera.cx + 0.5), record.intrinsics[3] = float(camera.cy + 0.5);
    record.range[0] = float(query.near_plane), record.range[1] = float(query.far_plane);
    record.range[2] = float(camera.width), record.range[3] = float(camera.height);
    const bool any_ahead = std::any_of(target.begin(), target.end(), [&](const Eigen::Vector3f& p) { return p.z() > query.near_plane; });
    SampleGrid inner, outer;
    if (any_ahead) {
      const PlaneRegion plane = projectedRegion(target, camera, query.near_plane, extendedPlane(camera, query.guard_band));
      const PlaneRegion region = intersection(plane, {0, 0, double(camera.width), double(camera.height)});
      inner = gridOver(region, config.samples, camera);
      const bool beyond_image = plane.u0 < 0 || plane.v0 < 0 || plane.u1 > camera.width || plane.v1 > camera.height;
      if (beyond_image) outer = gridOver(plane, config.samples, camera);
      double target_far = 0;
      for (const Eigen::Vector3f& p : target) target_far = std::max(target_far, double(p.z()));
      target_far = std::min(target_far, query.far_plane);
      const bool cull_target = target_surface.cullsBackFaces(cam_T_world, query.near_plane);
      record.triangles[0] = int(staged_corners.size() / 3);
      for (std::size_t i = 0; i + 2 < target.size(); i += 3)
        if (std::max({target[i].z(), target[i + 1].z(), target[i + 2].z()}) > query.near_plane && !(cull_target && target_surface.facesAway(i / 3, &target[i])))
          appendCorners(&target[i]);
      record.triangles[1] = int(staged_corners.size() / 3) - record.triangles[0];
      record.triangles[2] = int(staged_corners.size() / 3);
      // Occluders matter only inside the image.
      auto occluders = [&](const Surface& surface, const Eigen::Isometry3f& cam_T_surface) {
        if (region.empty()) return;
        const bool cull = surface.cullsBackFaces(cam_T_surface, query.near_plane);
        Eigen::Vector3f t[3];
        for (std::size_t i = 0; i + 2 < surface.corners.size(); i += 3) {
          for (int k = 0; k < 3; ++k) t[k] = cam_T_surface * surface.corners[i + k];
          if (!(cull && surface.facesAway(i / 3, t)) && mayOcclude(t, camera, query.near_plane, target_far, region)) appendCorners(t);
        }
      };
      for (std::size_t j = 0; j < objects.size(); ++j)
        if (j != std::size_t(query.target)) occluders(objects[j], cam_T_world);
      for (const ExtraInstance& instance : view.extra)
        occluders(extra_models[std::size_t(instance.model)], cam_T_world * instance.world_T_model.cast<float>());
      record.triangles[3] = int(staged_corners.size() / 3) - record.triangles[2];
    }
    const auto put = [](float* to, const SampleGrid& g) { to[0] = float(g.u0), to[1] = float(g.v0), to[2] = float(g.du), to[3] = float(g.dv); };
    put(record.inner, inner);
    put(record.outer, outer);
    tileGrid(std::int32_t(staged.size()), 0, inner);
    tileGrid(std::int32_t(staged.size()), 1, outer);
    record.size[0] = inner.nx, record.size[1] = inner.ny, record.size[2] = outer.nx, record.size[3] = outer.ny;
    staged.push_back(record);
    cell_areas.push_back({inner.du * inner.dv, outer.du * outer.dv});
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
  const geometry::CameraModel camera = query.scaledCamera();
  m.staged.clear();
  m.staged_tiles.clear();
  m.staged_corners.clear();
  m.cell_areas.clear();
  for (const Viewpoint& view : viewpoints) m.stage(query, camera, view);
  double occluders = 0;
  for (const GpuCandidate& c : m.staged) occluders += c.triangles[3];
  m.mean_occluders = occluders / double(m.staged.size());
  m.reserve(m.staged_tiles.size(), m.staged_corners.size());
  m.graph->beginFrame();
  std::memcpy(m.candidates.mapped(), m.staged.data(), m.staged.size() * sizeof(GpuCandidate));
  std::memcpy(m.tiles.mapped(), m.staged_tiles.data(), m.staged_tiles.size() * 16);
  std::memcpy(m.corners.mapped(), m.staged_corners.data(), m.staged_corners.size() * sizeof(Corner));
  std::memset(m.counts.mapped(), 0, m.staged.size() * 16);
  m.graph->execute();
  m.graph->wait();
  std::vector<ViewVisibility> results(viewpoints.size());
  const auto* counts = reinterpret_cast<const std::uint32_t*>(m.counts.mapped());
  for (std::size_t i = 0; i < results.size(); ++i) {
    const double inside = counts[4 * i] * m.cell_areas[i][0], outside = counts[4 * i + 2] * m.cell_areas[i][1];
    results[i].target_pixels = inside;
    if (counts[4 * i] > 0) {
      results[i].in_image = inside / (inside + outside);
      results[i].unoccluded = double(counts[4 * i + 1]) / double(counts[4 * i]);
    }
  }
  return results;
}

const graph::FrameTimings& VisibilityEngine::timings() const { return impl_->graph->timings(); }
double VisibilityEngine::meanOccluders() const { return impl_->mean_occluders; }

}  // namespace sensable::visibility
