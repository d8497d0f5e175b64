#pragma once
// The tracker that a tracking run (`sensable track`, a suite's sequence) drives: the
// plain one when every object has an initial pose, else, or when re-acquisition is
// asked for, one that finds objects by automatic initialisation. Its losses, finds and
// resumptions come back as events, frame by frame.
#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/track/tracker.h"
#include "tools/init_command.h"
#include "tools/tracking_inputs.h"

namespace sensable::init {
class AcquiringTracker;
}

namespace sensable::tools {

struct AutoInitSettings {
  std::vector<std::string> models;  // none, or one textured model per object ("-": the object's own)
  ViewOptions views;
  bool reacquire = false;
  int lost_frames = 5;
};

struct TrackingEvent {
  std::size_t frame = 0, object = 0;
  std::string event;          // lost, found, resumed or rejected
  int view = -1, verified = 0;  // found: the model view matched and the matches the render confirmed
  std::string describe(const std::string& model) const;  // "frame 3: cube.cao found (view 14, 34 verified matches)"
};

// [{frame, object, event[, view, verified]}], for the run's report.
nlohmann::json eventsJson(const std::vector<TrackingEvent>& events);

class RunTracker {
 public:
  // Moves `in.objects` into the tracker. InputError for a wrong count of init models.
  RunTracker(gpu::Context& context, TrackingInputs& in, const AutoInitSettings& settings);
  ~RunTracker();
  RunTracker(const RunTracker&) = delete;
  RunTracker& operator=(const RunTracker&) = delete;

  bool acquiring() const { return acquirer_ != nullptr; }
  // Frame `index`'s results per object; its events are appended to `events`.
  std::vector<track::ObjectResult> track(std::span<const std::uint8_t> frame, double time, std::size_t index,
                                         std::vector<TrackingEvent>& events);
  track::Tracker& tracker() { return *tracker_; }
  // Whether the last frame left `object` without a pose (not found yet, or lost and searched for).
  bool searching(std::size_t object) const { return object < searching_.size() && searching_[object]; }
  // Why the latest initialisation attempt for `object` failed; empty if none has.
  const std::string& lastFailure(std::size_t object) const;

 private:
  std::unique_ptr<init::AcquiringTracker> acquirer_;
  std::unique_ptr<track::Tracker> plain_;
  track::Tracker* tracker_ = nullptr;
  std::vector<bool> searching_;
  std::vector<std::string> failures_;
};

}  // namespace sensable::tools
