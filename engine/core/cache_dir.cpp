#include "engine/core/cache_dir.h"

#include <cstdlib>

namespace sensable {

std::filesystem::path cacheRoot() {
  if (const char* dir = std::getenv("SENSABLE_CACHE_DIR"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::filesystem::path(xdg) / "sensable";
  if (const char* home = std::getenv("HOME"); home && *home) return std::filesystem::path(home) / ".cache" / "sensable";
  return std::filesystem::temp_directory_path() / "sensable-cache";
}

}  // namespace sensable
