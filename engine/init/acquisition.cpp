#include "engine/init/acquisition.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"
#include "engine/eval/pose_metrics.h"
#include "engine/init/posit.h"

namespace sensable::init {

const char* acquisitionEventName(AcquisitionEvent e) {
  switch (e) {
    case AcquisitionEvent::None: return "none";
    case AcquisitionEvent::Lost: return "lost";
    case AcquisitionEvent::Found: return "found";
    case AcquisitionEvent::Resumed: return "resumed";
    case AcquisitionEvent::Rejected: return "rejected";
  }
  return "?";
}

namespace {

struct ObjectState {
  int lost_run = 0;
  bool searching = false;
  bool probation = false;   // handed over last frame: this frame's tracking decides
  double lost_since = 0;
  bool had_pose = false;     // a pose to predict a search region from
  int since_attempt = 1 << 20;
  std::vector<Eigen::Isometry3d> found;  // agreeing initialisations so far
};

}  // namespace

struct AcquiringTracker::Impl {
  gpu::Context& context;
  AcquisitionOptions options;
  std::vector<AcquisitionObject> objects;
  std::unique_ptr<track::Tracker> tracker;
  std::vector<std::unique_ptr<Initializer>> initializers;  // made when first needed
  std::vector<ObjectState> states;
  geometry::CameraModel camera;

  Initializer& initializer(std::size_t o) {
    if (!initializers[o]) {
      const render::Model& m = objects[o].appearance ? *objects[o].appearance : objects[o].model;
      initializers[o] = std::make_unique<Initializer>(context, m, camera, options.init);
    }
    return *initializers[o];
  }

  // The image box of the object's bounds at `pose`, grown by the margin; empty when behind the camera.
  InitOptions::Region regionAt(std::size_t o, const Eigen::Isometry3d& pose) const {
    const render::Bounds b = objects[o].model.bounds();
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner((k & 1 ? b.max : b.min).x(), (k & 2 ? b.max : b.min).y(), (k & 4 ? b.max : b.min).z());
      const Eigen::Vector3d c = pose * corner;
      if (!(c.z() > 0)) return {};
      const double u = camera.fx * c.x() / c.z() + camera.cx, v = camera.fy * c.y() / c.z() + camera.cy;
      x0 = std::min(x0, u), y0 = std::min(y0, v), x1 = std::max(x1, u), y1 = std::max(y1, v);
    }
    const double gx = options.region_margin * (x1 - x0), gy = options.region_margin * (y1 - y0);
    const int rx0 = std::max(0, int(x0 - gx)), ry0 = std::max(0, int(y0 - gy));
    const int rx1 = std::min(camera.width, int(x1 + gx) + 1), ry1 = std::min(camera.height, int(y1 + gy) + 1);
    if (rx1 <= rx0 || ry1 <= ry0) return {};
    return {rx0, ry0, rx1 - rx0, ry1 - ry0};
  }
};

AcquiringTracker::AcquiringTracker(gpu::Context& context, const track::TrackerConfig& config, std::vector<AcquisitionObject> objects,
                                   const AcquisitionOptions& options)
    : impl_(std::make_unique<Impl>(Impl{context, options, std::move(objects), nullptr, {}, {}, config.camera})) {
  Impl& m = *impl_;
  using image::PixelFormat;
  if (config.format != PixelFormat::Gray8 && config.format != PixelFormat::I420 && config.format != PixelFormat::NV12)
    throw InputError("acquisition", "format", "automatic initialisation reads gray, I420 or NV12 frames");
  if (options.lost_frames < 1 || options.attempt_every < 1 || options.agree < 1)
    throw InputError("acquisition", "lost_frames, attempt_every, agree", "must be at least 1");
  std::vector<track::TrackedObject> tracked;
  for (const AcquisitionObject& o : m.objects) tracked.push_back({o.name, o.model, o.initial_cam_T_obj});  // no pose: inactive
  m.tracker = std::make_unique<track::Tracker>(context, config, std::move(tracked));
  m.initializers.resize(m.objects.size());
  m.states.resize(m.objects.size());
  for (std::size_t o = 0; o < m.objects.size(); ++o) {
    m.states[o].searching = !m.objects[o].initial_cam_T_obj;
    m.states[o].had_pose = m.objects[o].initial_cam_T_obj.has_value();
  }
}

AcquiringTracker::~AcquiringTracker() = default;
track::Tracker& AcquiringTracker::tracker() { return *impl_->tracker; }

std::vector<AcquiredResult> AcquiringTracker::track(std::span<const std::uint8_t> frame, double timestamp) {
  Impl& m = *impl_;
  const std::vector<track::ObjectResult> tracked = m.tracker->track(frame, timestamp);
  // The luma plane leads every format accepted above.
  const std::span<const std::uint8_t> gray = frame.first(std::size_t(m.camera.width) * std::size_t(m.camera.height));
  std::vector<AcquiredResult> out(tracked.size());
  for (std::size_t o = 0; o < tracked.size(); ++o) {
    ObjectState& s = m.states[o];
    AcquiredResult& r = out[o];
    r.track = tracked[o];
    const bool lost = tracked[o].state == track::TrackState::Lost;
    if (!s.searching) {
      if (s.probation) {  // the first frame tracked from a found pose
        s.probation = false;
        if (!lost) {
          r.event = AcquisitionEvent::Resumed;
          s.lost_run = 0;
          continue;
        }
        r.event = AcquisitionEvent::Rejected;
        s.lost_run = m.options.lost_frames;  // straight back to searching
      } else {
        s.lost_run = lost ? s.lost_run + 1 : 0;
      }
      if (s.lost_run >= m.options.lost_frames) {
        m.tracker->setActive(o, false);
        s.searching = true;
        s.lost_since = timestamp;
        s.found.clear();
        // The search starts next frame, so that this one reports the loss (or the
        // rejection) rather than a find over it.
        s.since_attempt = m.options.attempt_every - 1;
        if (r.event == AcquisitionEvent::None) r.event = AcquisitionEvent::Lost;
        r.searching = true;
        continue;
      }
    }
    r.searching = s.searching;
    if (!s.searching || ++s.since_attempt < m.options.attempt_every) continue;
    s.since_attempt = 0;
    Initializer& init = m.initializer(o);
    const bool near_prediction = s.had_pose && timestamp - s.lost_since <= m.options.region_seconds;
    init.setRegion(near_prediction ? m.regionAt(o, tracked[o].cam_T_obj) : InitOptions::Region{});
    r.init = init.initialise(gray);
    r.attempted = true;
    if (!r.init.ok) {
      s.found.clear();
      continue;
    }
    // Agreeing successive poses (the object may move between attempts, so only
    // consecutive ones are compared), averaged on SE(3) for the hand-over.
    if (!s.found.empty() && (eval::translationError(r.init.cam_T_obj, s.found.back()) > m.options.agree_m ||
                             eval::rotationErrorDeg(r.init.cam_T_obj, s.found.back()) > m.options.agree_deg))
      s.found.clear();
    s.found.push_back(r.init.cam_T_obj);
    if (int(s.found.size()) < m.options.agree) continue;
    const Eigen::Isometry3d pose = s.found.size() == 1 ? s.found.front() : averagePoses(s.found);
    m.tracker->resetPose(o, pose);
    r.track.cam_T_obj = pose;  // this frame's result is the pose found in it
    s.found.clear();
    s.searching = false;
    s.probation = true;
    s.had_pose = true;
    r.searching = false;
    r.event = AcquisitionEvent::Found;
  }
  return out;
}

}  // namespace sensable::init
