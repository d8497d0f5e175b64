#include <algorithm>
#include <cctype>
#include <filesystem>

#include "engine/core/error.h"
#include "engine/core/file_exists.h"
#include "engine/render/model_loaders.h"

namespace sensable::render {

Model loadModel(const std::string& path, const LoadOptions& options) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (const char* problem = unreadableFileProblem(path)) throw ParseError(path, 0, problem);
  if (ext == ".gltf" || ext == ".glb") return loadGltf(path, options);
  if (ext == ".cao") return loadCao(path, options);
  if (ext == ".wrl") return loadWrl(path, options);
  throw ParseError(path, 0, "unknown model format '" + ext + "' (expected .gltf, .glb, .cao or .wrl)");
}

}  // namespace sensable::render
