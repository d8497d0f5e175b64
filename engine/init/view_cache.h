#pragma once
// The on-disk cache of model-view features: rendering and describing a dozen views
// takes about a second on lavapipe, loading them a few milliseconds. Files are keyed
// by everything that changes the features (model geometry and textures, camera, view
// sphere, SIFT options) and written atomically; a damaged or stale file is rebuilt.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/geometry/camera.h"
#include "engine/init/initializer.h"
#include "engine/render/model.h"

namespace sensable::init {

// 16 hex digits.
std::string viewCacheKey(const render::Model& model, const geometry::CameraModel& camera, const ViewSphere& sphere,
                         const SiftOptions& sift);

// nullopt when the file is absent, truncated or not a view cache of this version.
std::optional<std::vector<ViewFeatures>> loadViewFeatures(const std::filesystem::path& path);
// Writes through a temporary file and a rename. Returns false (and leaves nothing
// behind) when the directory cannot be written.
bool saveViewFeatures(const std::filesystem::path& path, const std::vector<ViewFeatures>& views);

}  // namespace sensable::init
