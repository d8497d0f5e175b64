#include "engine/track/tracker.h"

#include "engine/track/occluder_outline.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/core/error.h"
#include "engine/geometry/projection.h"
#include "engine/graph/frame_graph.h"
#include "engine/render/renderer.h"

namespace sensable::track {
namespace {

// Adds the wall time of its scope to a StageTimings field.
class StageClock {
 public:
  explicit StageClock(double& total_ms) : total_ms_(total_ms), start_(std::chrono::steady_clock::now()) {}
  ~StageClock() { total_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count(); }
  StageClock(const StageClock&) = delete;
  StageClock& operator=(const StageClock&) = delete;

 private:
  double& total_ms_;
  std::chrono::steady_clock::time_point start_;
};

std::vector<SearchNode> searchNodes(const std::vector<ControlNode>& nodes) {
  std::vector<SearchNode> out;
  out.reserve(nodes.size());
  for (const ControlNode& n : nodes)
    out.push_back({float(n.pixel.x()), float(n.pixel.y()), float(n.normal.x()), float(n.normal.y()), float(n.depth)});
  return out;
}

}  // namespace

const char* trackStateName(TrackState state) {
  switch (state) {
    case TrackState::Tracking: return "tracking";
    case TrackState::Degraded: return "degraded";
    case TrackState::Lost: return "lost";
  }
  return "?";
}

// The planes of the hidden-line depth renders: the camera frame, 1 cm to 100 m.
constexpr double kNear = 0.01, kFar = 100;

struct Tracker::Impl {
  Impl(gpu::Context& context, const TrackerConfig& config, std::vector<TrackedObject> objects, std::vector<render::Model> occluders);
  void extendGraph(graph::FrameGraph& g);
  void placeAllNodes();
  void moveNodes(int iteration);
  std::array<int, 4> modelWindow() const;
  void fit(int iteration);

  gpu::Context& context;
  TrackerConfig config;
  std::vector<TrackedObject> objects;
  std::vector<render::Model> occluder_models;  // known, not tracked
  std::vector<std::optional<Eigen::Isometry3d>> occluder_poses;  // camera frame; none: not drawn
  geometry::CameraModel pinhole;  // the undistorted images' camera
  std::vector<render::EdgeModel> edge_models;
  std::vector<render::Bounds> bounds;  // per object, model frame
  std::unique_ptr<render::Renderer> renderer;  // the hidden-line depth pass's; none when it casts rays
  std::vector<int> render_ids;  // the objects', then the known occluders'
  std::vector<std::unique_ptr<EdgeSearch>> searches;  // one per outer iteration
  std::unique_ptr<image::Frontend> frontend;

  std::vector<Eigen::Isometry3d> poses;  // being refined this frame
  std::vector<bool> active;              // inactive objects are neither searched nor drawn as occluders
  std::vector<PoseFilter> filters;
  std::vector<ObjectResult> results;
  std::vector<ControlNode> nodes;  // of the current iteration, hidden or not
  std::vector<NodeHits> hits;      // their search results, once read back
  render::DepthPassFrame depth_frame;  // what the hidden-line render draws
  // The objects' triangles, then the known occluders', model frame, when the
  // hidden-line test casts rays at them instead (empty otherwise); and those of this
  // frame, in the camera frame.
  std::vector<std::vector<Eigen::Vector3f>> triangles;
  std::vector<OccluderTriangle> occluders;
  std::vector<ControlNode> shown_nodes;  // the visible nodes of the last fit
  std::vector<double> shown_weights;     // and their IRLS weights
  std::vector<IrlsResult> fits;    // per object, of the last iteration
  std::vector<geometry::Matrix6d> camera_information;  // J^T J from camera-side generators (moving-camera filter)
  double last_time = 0;
  bool started = false;
  StageTimings stage_times;
};

Tracker::Impl::Impl(gpu::Context& ctx, const TrackerConfig& cfg, std::vector<TrackedObject> objs, std::vector<render::Model> known)
    : context(ctx),
      config(cfg),
      objects(std::move(objs)),
      occluder_models(std::move(known)),
      occluder_poses(occluder_models.size()),
      pinhole([&] {
        cfg.camera.validate("tracker camera");
        geometry::CameraModel p = cfg.camera;
        p.distortion.clear();
        return p;
      }()) {
  if (objects.empty()) throw InputError("tracker", "objects", "nothing to track");
  if (config.outer_iterations < 1 || config.outer_iterations > 8) throw InputError("tracker", "outer_iterations", "must be in [1, 8]");
  if (config.hysteresis_rounds < 1 || config.hysteresis_rounds > 32)
    throw InputError("tracker", "canny.hysteresis_rounds", "must be in [1, 32]");
  if (!(config.lost_below >= 0 && config.degraded_below >= config.lost_below && config.degraded_below <= 1))
    throw InputError("tracker", "confidence thresholds", "need 0 <= lost <= degraded <= 1");
  if (!(config.nodes.spacing >= 1)) throw InputError("tracker", "node spacing", "must be at least 1 pixel");
  for (const TrackedObject& o : objects) {
    if (o.initial_cam_T_obj) {
      const Eigen::Vector3d centre = *o.initial_cam_T_obj * (0.5f * (o.model.bounds().min + o.model.bounds().max)).cast<double>();
      if (!o.initial_cam_T_obj->matrix().allFinite()) throw InputError(o.name, "initial pose", "is not finite");
      if (!(centre.z() > 0)) throw InputError(o.name, "initial pose", "puts the model behind the camera");
    }
    edge_models.push_back(render::EdgeModel::build(o.model, config.edges));
    bounds.push_back(o.model.bounds());
    const Eigen::Isometry3d start = o.initial_cam_T_obj.value_or(Eigen::Isometry3d::Identity());  // unused while inactive
    poses.push_back(start);
    active.push_back(o.initial_cam_T_obj.has_value());
    filters.emplace_back(config.filter);
    ObjectResult r;
    r.cam_T_obj = start;
    r.state = o.initial_cam_T_obj ? TrackState::Tracking : TrackState::Lost;
    results.push_back(r);
  }
  std::size_t triangle_total = 0;
  for (const TrackedObject& o : objects) triangle_total += o.model.triangleCount();
  for (const render::Model& m : occluder_models) triangle_total += m.triangleCount();
  if (config.nodes.raycast_triangles < 0) throw InputError("tracker", "nodes.raycast_triangles", "must not be negative");
  if (triangle_total <= std::size_t(config.nodes.raycast_triangles)) {
    for (const TrackedObject& o : objects) triangles.push_back(o.model.trianglePositions());
    for (const render::Model& m : occluder_models) triangles.push_back(m.trianglePositions());
  }
  const int max_occluders = triangles.empty() ? 0 : std::max(1, int(triangle_total));
  if (triangles.empty()) {
    renderer = std::make_unique<render::Renderer>(ctx, render::RendererConfig{cfg.camera.width, cfg.camera.height, render::kRenderDepth});
    for (const TrackedObject& o : objects) render_ids.push_back(renderer->addModel(o.model));
    for (const render::Model& m : occluder_models) render_ids.push_back(renderer->addModel(m));
  }
  fits.resize(objects.size());
  camera_information.assign(objects.size(), geometry::Matrix6d::Zero());
  for (int i = 0; i < config.outer_iterations; ++i)
    searches.push_back(std::make_unique<EdgeSearch>(ctx, config.max_nodes, config.search, 1, max_occluders));
  image::FrontendConfig fc;
  fc.width = config.camera.width;
  fc.height = config.camera.height;
  fc.format = config.format;
  fc.camera = config.camera;
  fc.outputs = config.search.check_direction ? unsigned(image::kOutputGradient) : 0u;
  fc.frames_in_flight = 1;
  fc.hysteresis_rounds = config.hysteresis_rounds;
  fc.extend = [this](graph::FrameGraph& g) { extendGraph(g); };
  frontend = std::make_unique<image::Frontend>(ctx, fc);
  frontend->setCanny(config.canny);
  frontend->setGpuTimestamps(config.gpu_timestamps);
}

void Tracker::Impl::extendGraph(graph::FrameGraph& g) {
  EdgeSearch::Inputs inputs;
  inputs.edges = g.blackboard().get<graph::BufferHandle>("edge_bits");
  inputs.magnitude = g.blackboard().get<graph::BufferHandle>("magnitude_sector");
  if (config.search.check_direction) inputs.gradient = g.blackboard().get<graph::BufferHandle>("gradient");
  inputs.width = config.camera.width, inputs.height = config.camera.height;
  inputs.stride = image::Frontend::rowStride(inputs.width);
  inputs.edge_words = image::Frontend::edgeWordsPerRow(inputs.width);
  // One hidden-line test per frame, at the predicted poses: the later iterations move
  // the nodes it passed instead of placing new ones. Its depth render, unless it casts
  // rays.
  if (triangles.empty())
    inputs.depth = renderer->addDepthPass(g, "hidden_line_depth", [this]() -> const render::DepthPassFrame& { return depth_frame; });
  graph::BufferHandle node_buffer = searches[0]->importNodes(g);
  for (int it = 0; it < config.outer_iterations; ++it) {
    const graph::BufferHandle found = searches[std::size_t(it)]->addTo(g, node_buffer, inputs);
    const bool last = it + 1 == config.outer_iterations;
    graph::BufferHandle next = last ? graph::BufferHandle{} : searches[std::size_t(it + 1)]->importNodes(g);
    struct Fit {
      graph::BufferHandle next_nodes;
    };
    next = g.addPass<Fit>(
                "fit_" + std::to_string(it), graph::PassKind::Host,
                [&](graph::PassBuilder& b, Fit& d) {
                  b.read(found, graph::Access::HostRead);
                  if (next.valid()) d.next_nodes = b.write(next, graph::Access::HostWrite);
                  else b.sideEffect();
                },
                [this, it, last](const Fit&, graph::PassContext&) {
                  fit(it);
                  if (!last) moveNodes(it + 1);
                })
               .next_nodes;
    node_buffer = next;
  }
}

// The pixels the objects can cover at their current poses: their bounding boxes'
// projected corners, with room for the node test's neighbour samples. The whole image
// (all zero) when a box reaches behind the camera.
std::array<int, 4> Tracker::Impl::modelWindow() const {
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (std::size_t o = 0; o < objects.size(); ++o) {
    const render::Bounds& b = bounds[o];
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p(corner & 1 ? b.max.x() : b.min.x(), corner & 2 ? b.max.y() : b.min.y(), corner & 4 ? b.max.z() : b.min.z());
      const Eigen::Vector3d c = poses[o] * p;
      if (c.z() < 0.02) return {0, 0, 0, 0};
      const Eigen::Vector2d px = geometry::projectToPixel(pinhole, c);
      x0 = std::min(x0, px.x()), y0 = std::min(y0, px.y()), x1 = std::max(x1, px.x()), y1 = std::max(y1, px.y());
    }
  }
  const int w = pinhole.width, h = pinhole.height, pad = 3;
  const std::array<int, 4> window{std::clamp(int(std::floor(x0)) - pad, 0, w), std::clamp(int(std::floor(y0)) - pad, 0, h),
                                  std::clamp(int(std::ceil(x1)) + pad + 1, 0, w), std::clamp(int(std::ceil(y1)) + pad + 1, 0, h)};
  if (window[2] <= window[0] || window[3] <= window[1]) return {0, 0, 0, 0};  // off screen: let the renderer see everything
  return window;
}

// Places the candidate nodes at the predicted poses, and sets up the first search's
// hidden-line test: what the depth render draws, or the triangles the rays meet.
void Tracker::Impl::placeAllNodes() {
  const StageClock clock(stage_times.project);
  HiddenLineTest test{true, kNear, kFar, config.nodes.depth_tolerance, {0, 0, 0, 0}, {pinhole.fx, pinhole.fy, pinhole.cx, pinhole.cy}};
  // What hides nodes: the active objects at their predicted poses, and the known
  // occluders placed for this frame.
  std::vector<std::pair<std::size_t, Eigen::Isometry3d>> drawn;  // index into render_ids / triangles, pose
  for (std::size_t o = 0; o < objects.size(); ++o)
    if (active[o]) drawn.emplace_back(o, poses[o]);
  for (std::size_t k = 0; k < occluder_poses.size(); ++k)
    if (occluder_poses[k]) drawn.emplace_back(objects.size() + k, *occluder_poses[k]);
  if (triangles.empty()) {
    depth_frame.instances.clear();
    for (const auto& [index, pose] : drawn)
      depth_frame.instances.push_back({render_ids[index], pose, std::uint32_t(index + 1)});  // the camera frame serves as the world
    depth_frame.view = render::PerspectiveView{pinhole, Eigen::Isometry3d::Identity(), kNear, kFar};
    depth_frame.view.window = test.window = modelWindow();
  } else {
    occluders.clear();
    for (const auto& [index, pose_d] : drawn) {
      const Eigen::Affine3f pose = pose_d.cast<float>();
      for (std::size_t k = 0; k + 2 < triangles[index].size(); k += 3) {
        OccluderTriangle t;
        for (auto [corner, c] : {std::pair{&t.a, 0}, std::pair{&t.b, 1}, std::pair{&t.c, 2}}) {
          const Eigen::Vector3f p = pose * triangles[index][k + std::size_t(c)];
          *corner = {p.x(), p.y(), p.z(), 0};
        }
        occluders.push_back(t);
      }
    }
    searches[0]->setOccluders(0, occluders);
  }
  nodes.clear();
  for (std::size_t o = 0; o < objects.size(); ++o)
    if (active[o]) placeNodes(pinhole, edge_models[o].edgesAt(poses[o]), poses[o], int(o), config.nodes, nodes);
  std::vector<OccluderOutline> outlines;  // of the known occluders: nodes beside them would find their edges
  for (std::size_t k = 0; k < occluder_poses.size(); ++k) {
    if (!occluder_poses[k]) continue;
    const render::Bounds b = occluder_models[k].bounds();
    if (std::optional<OccluderOutline> o = boxOutline(pinhole, {b.min.cast<double>(), b.max.cast<double>()}, *occluder_poses[k], kNear))
      outlines.push_back(std::move(*o));
  }
  dropNodesNearOutlines(outlines, config.search.cutoff, nodes);
  if (nodes.size() > std::size_t(config.max_nodes)) {
    spdlog::warn("tracker: {} control nodes, keeping the first {} (raise max_nodes or the spacing)", nodes.size(), config.max_nodes);
    nodes.resize(std::size_t(config.max_nodes));
  }
  searches[0]->setNodes(0, searchNodes(nodes));
  searches[0]->setHiddenLine(test);
}

// The visible nodes of the last search, moved to the refined poses for the next one,
// which needs no hidden-line test.
void Tracker::Impl::moveNodes(int iteration) {
  const StageClock clock(stage_times.project);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < nodes.size() && i < hits.size(); ++i)
    if (!hits[i].hidden) nodes[kept++] = nodes[i];
  nodes.resize(kept);
  reprojectNodes(pinhole, poses, config.nodes, nodes);
  EdgeSearch& search = *searches[std::size_t(iteration)];
  search.setNodes(0, searchNodes(nodes));
  HiddenLineTest off;
  off.enabled = false;
  search.setHiddenLine(off);
}

void Tracker::Impl::fit(int iteration) {
  const StageClock clock(stage_times.fit);
  hits = searches[std::size_t(iteration)]->hits(0);
  std::vector<double> weights(nodes.size(), 0.0);
  const bool last = iteration + 1 == config.outer_iterations;
  for (std::size_t o = 0; o < objects.size(); ++o) {
    std::vector<NodeMeasurement> measurements;
    std::vector<std::size_t> index;
    geometry::Matrix6d camera_info = geometry::Matrix6d::Zero();
    for (std::size_t i = 0; i < nodes.size() && i < hits.size(); ++i) {
      if (nodes[i].object != int(o) || hits[i].hidden) continue;
      NodeMeasurement m;
      m.jacobian = nodeJacobian(pinhole, poses[o], nodes[i].point, nodes[i].normal, MotionFrame::Object);
      m.hypotheses = hits[i].count;
      for (int k = 0; k < hits[i].count; ++k) m.distances[std::size_t(k)] = hits[i].distance[std::size_t(k)];
      if (last && m.hypotheses > 0 && config.filter.frame == MotionFrame::Camera) {
        const geometry::Vector6d jc = nodeJacobian(pinhole, poses[o], nodes[i].point, nodes[i].normal, MotionFrame::Camera);
        camera_info += jc * jc.transpose();
      }
      measurements.push_back(m);
      index.push_back(i);
    }
    IrlsResult r = solveIrls(measurements, config.irls);
    for (std::size_t k = 0; k < index.size(); ++k) weights[index[k]] = r.weights[k];
    if (r.solved) poses[o] = applyMotion(poses[o], r.motion, MotionFrame::Object);
    fits[o] = std::move(r);
    if (last) camera_information[o] = camera_info;
  }
  if (!last) return;
  shown_nodes.clear();
  shown_weights.clear();
  for (std::size_t i = 0; i < nodes.size() && i < hits.size(); ++i) {
    if (hits[i].hidden) continue;
    shown_nodes.push_back(nodes[i]);
    shown_weights.push_back(weights[i]);
  }
}

Tracker::Tracker(gpu::Context& context, const TrackerConfig& config, std::vector<TrackedObject> objects,
                 std::vector<render::Model> occluders)
    : impl_(std::make_unique<Impl>(context, config, std::move(objects), std::move(occluders))) {}
Tracker::~Tracker() = default;

std::vector<ObjectResult> Tracker::track(std::span<const std::uint8_t> frame, double timestamp) {
  Impl& m = *impl_;
  if (!std::isfinite(timestamp)) throw InputError("tracker", "timestamp", "is not finite");
  if (m.started && !(timestamp > m.last_time))
    throw InputError("tracker", "timestamp", "must increase from frame to frame (got " + std::to_string(timestamp) + " after " +
                                                 std::to_string(m.last_time) + ")");
  const double dt = m.started ? timestamp - m.last_time : 0;
  m.stage_times = {};
  const StageClock total_clock(m.stage_times.total);
  std::vector<Eigen::Isometry3d> predicted(m.objects.size());
  for (std::size_t o = 0; o < m.objects.size(); ++o) {
    const StageClock clock(m.stage_times.predict);
    if (m.config.use_filter && m.filters[o].initialised()) {
      m.filters[o].predict(dt);
      predicted[o] = m.filters[o].pose();
    } else {
      predicted[o] = m.results[o].cam_T_obj;
    }
    m.poses[o] = predicted[o];
  }
  m.placeAllNodes();
  if (m.nodes.empty()) {  // nothing active in view: no image work this frame
    for (std::size_t o = 0; o < m.objects.size(); ++o) {
      ObjectResult& r = m.results[o];
      r.confidence = 0, r.nodes = 0, r.state = TrackState::Lost;
      if (m.active[o] && m.config.use_filter && m.filters[o].initialised()) r.cam_T_obj = m.filters[o].pose();
    }
    m.last_time = timestamp;
    m.started = true;
    return m.results;
  }
  // Region of interest: where the nodes can look, with room for the later iterations.
  const int w = m.config.camera.width, h = m.config.camera.height;
  int x0 = 0, y0 = 0, x1 = w, y1 = h;
  if (m.config.roi_margin >= 0 && !m.nodes.empty()) {
    double min_x = 1e9, min_y = 1e9, max_x = -1e9, max_y = -1e9;
    for (const ControlNode& n : m.nodes) {
      min_x = std::min(min_x, n.pixel.x()), max_x = std::max(max_x, n.pixel.x());
      min_y = std::min(min_y, n.pixel.y()), max_y = std::max(max_y, n.pixel.y());
    }
    const double grow = m.config.search.cutoff + m.config.roi_margin;
    x0 = std::max(0, int(std::floor(min_x - grow))), y0 = std::max(0, int(std::floor(min_y - grow)));
    x1 = std::min(w, int(std::ceil(max_x + grow)) + 1), y1 = std::min(h, int(std::ceil(max_y + grow)) + 1);
  }
  m.frontend->setRoi(image::Roi{x0, y0, x1 - x0, y1 - y0});
  for (auto& search : m.searches) search->setRoi(x0, y0, x1, y1);
  {
    const StageClock clock(m.stage_times.graph);
    m.frontend->process(frame);  // front end, then search and fit per outer iteration
  }

  for (std::size_t o = 0; o < m.objects.size(); ++o) {
    const StageClock clock(m.stage_times.filter);
    ObjectResult& r = m.results[o];
    if (!m.active[o]) {  // keeps its last pose; the filter waits for resetPose()
      r.confidence = 0, r.nodes = 0, r.state = TrackState::Lost;
      continue;
    }
    const IrlsResult& fit = m.fits[o];
    r.nodes = int(fit.weights.size());
    r.confidence = fit.solved ? fitConfidence(fit) : 0.0;
    r.state = r.confidence < m.config.lost_below ? TrackState::Lost
                                                 : (r.confidence < m.config.degraded_below ? TrackState::Degraded : TrackState::Tracking);
    const bool measured = r.state != TrackState::Lost;
    if (m.config.use_filter) {
      if (!m.filters[o].initialised()) {
        m.filters[o].reset(measured ? m.poses[o] : predicted[o]);
      } else if (measured) {
        const geometry::Matrix6d& info = m.config.filter.frame == MotionFrame::Object ? fit.information : m.camera_information[o];
        const Eigen::FullPivLU<geometry::Matrix6d> lu(info);
        if (lu.isInvertible()) m.filters[o].update(m.poses[o], lu.inverse());
      }
      r.cam_T_obj = m.filters[o].pose();  // the posterior: the measurement smoothed by the motion model
      r.twist = m.filters[o].twist();
      r.covariance = m.filters[o].covariance().topLeftCorner<6, 6>();
    } else {
      r.cam_T_obj = measured ? m.poses[o] : predicted[o];
    }
  }
  m.last_time = timestamp;
  m.started = true;
  return m.results;
}

void Tracker::setActive(std::size_t object, bool active) {
  if (object >= impl_->objects.size()) throw InputError("tracker", "object", "no object " + std::to_string(object));
  impl_->active[object] = active;
}

bool Tracker::active(std::size_t object) const { return object < impl_->active.size() && impl_->active[object]; }

void Tracker::resetPose(std::size_t object, const Eigen::Isometry3d& cam_T_obj) {
  Impl& m = *impl_;
  if (object >= m.objects.size()) throw InputError("tracker", "object", "no object " + std::to_string(object));
  if (!cam_T_obj.matrix().allFinite()) throw InputError(m.objects[object].name, "pose", "is not finite");
  m.results[object].cam_T_obj = cam_T_obj;
  m.poses[object] = cam_T_obj;
  m.filters[object] = PoseFilter(m.config.filter);  // starts again from the next measurement
  m.active[object] = true;
}

void Tracker::setOccluderPose(std::size_t occluder, const std::optional<Eigen::Isometry3d>& cam_T_occluder) {
  Impl& m = *impl_;
  if (occluder >= m.occluder_poses.size()) throw InputError("tracker", "occluder", "no known occluder " + std::to_string(occluder));
  if (cam_T_occluder && !cam_T_occluder->matrix().allFinite()) throw InputError("tracker", "occluder pose", "is not finite");
  m.occluder_poses[occluder] = cam_T_occluder;
}

const TrackerConfig& Tracker::config() const { return impl_->config; }
const graph::FrameTimings& Tracker::timings() const { return impl_->frontend->timings(); }
const StageTimings& Tracker::stageTimings() const { return impl_->stage_times; }
void Tracker::setGpuTimestamps(bool enabled) { impl_->frontend->setGpuTimestamps(enabled); }
const std::vector<ControlNode>& Tracker::lastNodes() const { return impl_->shown_nodes; }
const std::vector<double>& Tracker::lastWeights() const { return impl_->shown_weights; }

}  // namespace sensable::track
