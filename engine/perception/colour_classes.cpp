#include "engine/perception/colour_classes.h"

#include <algorithm>
#include <cmath>

#include "engine/core/atomic_file.h"
#include "engine/core/yaml_reader.h"

namespace sensable::perception {

bool ColourClass::contains(std::uint8_t y, std::uint8_t u, std::uint8_t v) const {
  return y >= low[0] && y <= high[0] && u >= low[1] && u <= high[1] && v >= low[2] && v <= high[2];
}

std::vector<ColourClass> loadColourClasses(const std::string& path) {
  const YAML::Node root = loadYamlFile(path, "colour classes");
  const YamlReader reader(path, "colour classes key");
  std::vector<ColourClass> classes;
  reader.map(root, "", {{"classes", [&](const YAML::Node& list, const std::string& field) {
                           if (!list.IsMap() || list.size() == 0) reader.fail(field, "must map at least one class name to its bounds");
                           for (const auto& item : list) {
                             ColourClass c;
                             c.name = reader.keyName(item.first, field);
                             const std::string prefix = field + "." + c.name;
                             bool seen[3] = {false, false, false};
                             auto channel = [&](int index) {
                               return [&, index](const YAML::Node& bounds, const std::string& f) {
                                 const auto pair = reader.get<std::vector<int>>(bounds, f);
                                 if (pair.size() != 2) reader.fail(f, "must be [low, high]");
                                 if (pair[0] < 0 || pair[1] > 255 || pair[0] > pair[1])
                                   reader.fail(f, "needs 0 <= low <= high <= 255");
                                 c.low[std::size_t(index)] = std::uint8_t(pair[0]), c.high[std::size_t(index)] = std::uint8_t(pair[1]);
                                 seen[index] = true;
                               };
                             };
                             reader.map(item.second, prefix, {{"y", channel(0)}, {"u", channel(1)}, {"v", channel(2)}});
                             for (int i = 0; i < 3; ++i)
                               if (!seen[i]) reader.fail(prefix, std::string("has no '") + "yuv"[i] + "' bounds");
                             classes.push_back(std::move(c));
                           }
                         }}});
  if (classes.empty()) reader.fail("classes", "is missing or empty");
  if (classes.size() > std::size_t(kMaxColourClasses)) reader.fail("classes", "holds more than 8 classes");
  return classes;
}

void saveColourClasses(const std::string& path, const std::vector<ColourClass>& classes) {
  std::string text = "# Marker colour classes: inclusive Y, U, V bounds (sensable calibrate-colours)\nclasses:\n";
  for (const ColourClass& c : classes) {
    text += "  " + c.name + ": {";
    for (int i = 0; i < 3; ++i)
      text += std::string(i ? ", " : "") + "yuv"[i] + ": [" + std::to_string(c.low[std::size_t(i)]) + ", " +
              std::to_string(c.high[std::size_t(i)]) + "]";
    text += "}\n";
  }
  if (!writeFileAtomically(path, text)) throw InputError(path, "colour classes", "could not be written");
}

ColourClass sampleColourClass(const std::string& name, std::span<const std::array<std::uint8_t, 3>> pixels, double margin) {
  if (pixels.empty()) throw InputError("colour class '" + name + "'", "samples", "none were given");
  ColourClass c;
  c.name = name;
  for (std::size_t ch = 0; ch < 3; ++ch) {
    double sum = 0, squares = 0;
    int lo = 255, hi = 0;
    for (const auto& p : pixels) {
      sum += p[ch], squares += double(p[ch]) * p[ch];
      lo = std::min<int>(lo, p[ch]), hi = std::max<int>(hi, p[ch]);
    }
    const double mean = sum / double(pixels.size());
    const double sigma = std::sqrt(std::max(0.0, squares / double(pixels.size()) - mean * mean));
    // Clamped as doubles: a large margin would overflow an int.
    c.low[ch] = std::uint8_t(std::clamp(std::floor(std::min<double>(lo, mean - margin * sigma)), 0.0, 255.0));
    c.high[ch] = std::uint8_t(std::clamp(std::ceil(std::max<double>(hi, mean + margin * sigma)), 0.0, 255.0));
  }
  return c;
}

}  // namespace sensable::perception
