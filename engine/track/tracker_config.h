#pragma once
// Tracker settings from a YAML file (tools/tracker_defaults.yaml lists every key with
// its default). Keys override the configuration passed in; unknown keys and wrong
// types are refused naming the file and the key.
#include <string>

#include "engine/track/tracker.h"

namespace sensable::track {

TrackerConfig loadTrackerConfig(const std::string& path, TrackerConfig base = {});
// The same from YAML text (an empty document changes nothing); `source` names it in
// messages, e.g. "suite.yaml: sequences[1].config".
TrackerConfig parseTrackerConfig(const std::string& yaml, const std::string& source, TrackerConfig base = {});

}  // namespace sensable::track
