#pragma once
// Tracker settings from a YAML file (tools/tracker_defaults.yaml lists every key with
// its default). Keys override the configuration passed in; unknown keys and wrong
// types are refused naming the file and the key.
#include <string>

#include "engine/track/tracker.h"

namespace sensable::track {

TrackerConfig loadTrackerConfig(const std::string& path, TrackerConfig base = {});

}  // namespace sensable::track
