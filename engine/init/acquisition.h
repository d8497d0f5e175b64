#pragma once
// Tracking that starts and restarts itself (thesis §6.8 with step H, and beyond it):
// objects without an initial pose, and objects whose confidence has stayed below the
// tracker's lost threshold for M frames, are searched for by automatic
// initialisation, near the filter's prediction first and then over the whole image.
// A found pose is handed to the tracker once successive initialisations agree (their
// SE(3) average, eq. 6.25), and tracking counts as resumed only when tracking from it
// gives confidence above the lost threshold. Every loss and recovery is reported.
#include <Eigen/Geometry>

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/init/initializer.h"
#include "engine/track/tracker.h"

namespace sensable::init {

struct AcquisitionOptions {
  int lost_frames = 5;          // M: consecutive lost frames before the search starts
  int attempt_every = 3;        // frames between initialisation attempts while searching
  int agree = 1;                // successive agreeing initialisations needed for a hand-over
  double agree_m = 0.02, agree_deg = 5;
  double region_seconds = 0.5;  // after a loss, search around the prediction for this long
  double region_margin = 0.5;   // the predicted image box grown by this fraction of its size per side
  InitOptions init;
};

struct AcquisitionObject {
  std::string name;
  render::Model model;                    // tracked by its edges
  std::optional<render::Model> appearance;  // textured model for initialisation; none: `model`
  std::optional<Eigen::Isometry3d> initial_cam_T_obj;  // none: found by initialisation
};

enum class AcquisitionEvent { None, Lost, Found, Resumed, Rejected };
const char* acquisitionEventName(AcquisitionEvent event);

struct AcquiredResult {
  track::ObjectResult track;
  bool searching = false;  // no pose is being tracked: track.cam_T_obj is the last one
  AcquisitionEvent event = AcquisitionEvent::None;
  InitResult init;         // of this frame's attempt, when one ran (init.view >= -1 and why/ok)
  bool attempted = false;
};

class AcquiringTracker {
 public:
  // InputError for a frame format initialisation cannot read (it needs gray, I420 or NV12).
  AcquiringTracker(gpu::Context& context, const track::TrackerConfig& config, std::vector<AcquisitionObject> objects,
                   const AcquisitionOptions& options = {});
  ~AcquiringTracker();
  AcquiringTracker(const AcquiringTracker&) = delete;
  AcquiringTracker& operator=(const AcquiringTracker&) = delete;

  std::vector<AcquiredResult> track(std::span<const std::uint8_t> frame, double timestamp);
  track::Tracker& tracker();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sensable::init
