#include "engine/core/file_pattern.h"

#include <algorithm>
#include <optional>

#include "engine/core/error.h"

namespace sensable {
namespace {

constexpr std::size_t kLongestPath = 4095;
constexpr int kWidestField = 20;

struct Conversion {
  std::size_t begin = 0, end = 0;  // the "%..d" span in the pattern
  bool zero_pad = false;
  int width = 0;
};

// The pattern's one conversion, if it has exactly one '%' and that starts %[0][N]d.
std::optional<Conversion> conversionOf(const std::string& pattern) {
  if (std::count(pattern.begin(), pattern.end(), '%') != 1) return std::nullopt;
  Conversion c;
  c.begin = pattern.find('%');
  std::size_t i = c.begin + 1;
  if (i < pattern.size() && pattern[i] == '0') c.zero_pad = true, ++i;
  while (i < pattern.size() && pattern[i] >= '0' && pattern[i] <= '9') {
    c.width = 10 * c.width + (pattern[i] - '0');
    if (c.width > kWidestField) return std::nullopt;
    ++i;
  }
  if (i >= pattern.size() || pattern[i] != 'd') return std::nullopt;
  c.end = i + 1;
  return c;
}

}  // namespace

bool isIndexPattern(const std::string& pattern) { return conversionOf(pattern).has_value(); }

std::string patternFile(const std::string& pattern, int index) {
  const auto c = conversionOf(pattern);
  if (!c) throw InputError(pattern, "file pattern", "needs one integer conversion such as %04d, and no other '%'");
  // As printf: the sign goes before zeros, after spaces.
  const long long value = index;
  const std::string digits = std::to_string(value < 0 ? -value : value), sign = value < 0 ? "-" : "";
  const std::size_t used = digits.size() + sign.size(), pad = std::size_t(c->width) > used ? std::size_t(c->width) - used : 0;
  const std::string field = c->zero_pad ? sign + std::string(pad, '0') + digits : std::string(pad, ' ') + sign + digits;
  std::string name = pattern.substr(0, c->begin) + field + pattern.substr(c->end);
  if (name.size() > kLongestPath) throw InputError(pattern, "file pattern", "expands to a path that is too long");
  return name;
}

}  // namespace sensable
