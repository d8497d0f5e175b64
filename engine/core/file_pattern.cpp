#include "engine/core/file_pattern.h"

#include <algorithm>
#include <cstdio>

#include "engine/core/error.h"

namespace sensable {

bool isIndexPattern(const std::string& pattern) {
  return std::count(pattern.begin(), pattern.end(), '%') == 1 && pattern.find("%%") == std::string::npos;
}

std::string patternFile(const std::string& pattern, int index) {
  char name[4096];
  const int length = std::snprintf(name, sizeof name, pattern.c_str(), index);
  if (length < 0 || length >= int(sizeof name)) throw InputError(pattern, "file pattern", "expands to a path that is too long");
  return name;
}

}  // namespace sensable
