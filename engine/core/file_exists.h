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

// Why `path` cannot be opened as a file to read: "does not exist", "is a directory,
// not a file", or nullptr when it can be tried. A directory opens as a stream on
// Linux and fails only on the first read, with an exception no parser expects.
inline const char* unreadableFileProblem(const std::filesystem::path& path) noexcept {
  std::error_code ignored;
  const auto status = std::filesystem::status(path, ignored);
  if (!std::filesystem::exists(status)) return "does not exist";
  if (std::filesystem::is_directory(status)) return "is a directory, not a file";
  return nullptr;
}

}  // namespace sensable
