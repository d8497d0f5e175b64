#include "tools/run_tracker.h"

#include <nlohmann/json.hpp>

#include <algorithm>

#include "engine/core/error.h"
#include "engine/init/acquisition.h"

namespace sensable::tools {

std::string TrackingEvent::describe(const std::string& model) const {
  std::string text = "frame " + std::to_string(frame) + ": " + model + " " + event;
  if (event == "found") text += " (view " + std::to_string(view) + ", " + std::to_string(verified) + " verified matches)";
  return text;
}

nlohmann::json eventsJson(const std::vector<TrackingEvent>& events) {
  nlohmann::json list = nlohmann::json::array();
  for (const TrackingEvent& e : events) {
    nlohmann::json j = {{"frame", e.frame}, {"object", e.object}, {"event", e.event}};
    if (e.event == "found") j["view"] = e.view, j["verified"] = e.verified;
    list.push_back(j);
  }
  return list;
}

RunTracker::RunTracker(gpu::Context& context, TrackingInputs& in, const AutoInitSettings& settings) {
  const bool acquiring = settings.reacquire || std::any_of(in.objects.begin(), in.objects.end(),
                                                           [](const track::TrackedObject& t) { return !t.initial_cam_T_obj; });
  if (!acquiring) {
    plain_ = std::make_unique<track::Tracker>(context, in.config, std::move(in.objects));
    tracker_ = plain_.get();
    return;
  }
  if (!settings.models.empty() && settings.models.size() != in.objects.size())
    throw InputError("init models", std::to_string(settings.models.size()) + " given",
                     "need none or one per model (" + std::to_string(in.objects.size()) + ")");
  std::vector<init::AcquisitionObject> objects;
  for (std::size_t i = 0; i < in.objects.size(); ++i) {
    track::TrackedObject& t = in.objects[i];
    init::AcquisitionObject a{t.name, std::move(t.model), std::nullopt, t.initial_cam_T_obj};
    if (!settings.models.empty() && settings.models[i] != "-") a.appearance = loadModelSpec(settings.models[i]).second;
    objects.push_back(std::move(a));
  }
  in.objects.clear();
  init::AcquisitionOptions options;
  options.lost_frames = settings.lost_frames;
  applyViewOptions(settings.views, options.init);
  searching_.assign(objects.size(), false);
  failures_.assign(objects.size(), std::string());
  acquirer_ = std::make_unique<init::AcquiringTracker>(context, in.config, std::move(objects), options);
  tracker_ = &acquirer_->tracker();
}

RunTracker::~RunTracker() = default;

const std::string& RunTracker::lastFailure(std::size_t object) const {
  static const std::string none;
  return object < failures_.size() ? failures_[object] : none;
}

std::vector<track::ObjectResult> RunTracker::track(std::span<const std::uint8_t> frame, double time, std::size_t index,
                                                   std::vector<TrackingEvent>& events) {
  if (!acquirer_) return plain_->track(frame, time);
  std::vector<track::ObjectResult> results;
  for (const init::AcquiredResult& a : acquirer_->track(frame, time)) {
    searching_[results.size()] = a.searching;
    if (a.attempted && !a.init.ok) failures_[results.size()] = a.init.why;
    if (a.event != init::AcquisitionEvent::None)
      events.push_back({index, results.size(), init::acquisitionEventName(a.event), a.init.view, a.init.verified});
    results.push_back(a.track);
  }
  return results;
}

}  // namespace sensable::tools
