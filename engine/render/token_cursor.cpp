#include "engine/render/token_cursor.h"

#include <cmath>

namespace sensable::render {

std::optional<double> parseNumber(const std::string& text) {
  std::size_t used = 0;
  try {
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

std::optional<long> parseInteger(const std::string& text) {
  std::size_t used = 0;
  try {
    const long v = std::stol(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

}  // namespace sensable::render
