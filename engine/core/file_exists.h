#pragma once
// Whether a user's path names anything. std::filesystem::exists throws for a name
// that cannot be looked up at all (too long, a loop of links); this says false, so
// that the caller refuses the file by name like any other missing one.
#include <filesystem>
#include <system_error>

namespace sensable {

inline bool fileExists(const std::filesystem::path& path) noexcept {
  std::error_code ignored;
  return std::filesystem::exists(path, ignored);
}

}  // namespace sensable
