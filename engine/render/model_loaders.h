#pragma once
// Model files: glTF 2.0 (.gltf, .glb), ViSP .cao (V1) and VRML97 (.wrl, the
// IndexedFaceSet subset). Malformed files throw ParseError naming the file, the line
// where the format has lines, and the problem.
#include <string>

#include "engine/render/model.h"

namespace sensable::render {

struct LoadOptions {
  int curve_segments = 32;  // facets of a cylinder side or a circle
};

// By extension (case-insensitive).
Model loadModel(const std::string& path, const LoadOptions& options = {});

Model loadCao(const std::string& path, const LoadOptions& options = {});
Model loadWrl(const std::string& path, const LoadOptions& options = {});
Model loadGltf(const std::string& path, const LoadOptions& options = {});

}  // namespace sensable::render
