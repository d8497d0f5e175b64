#include "tools/cli_errors.h"
#include "tools/calibrate_colours.h"

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "engine/core/error.h"
#include "engine/perception/colour_classes.h"
#include "tools/cli_options.h"

namespace sensable::tools {

void addCalibrateColoursOptions(CLI::App& app, CalibrateColoursOptions& o) {
  app.add_option("frame", o.frame, "a raw UYVY frame (width * height * 2 bytes)")->required()->check(existingFile());
  app.add_option("--size", o.size, "the frame's size, WIDTHxHEIGHT")->required()->check(frameSize());
  app.add_option("--class", o.classes, "NAME=X,Y,W,H: a rectangle showing only that marker (repeat per class)")->required();
  app.add_option("--margin", o.margin, "sigmas each channel's box grows by beyond the samples")->capture_default_str()->check(inRange(0, 20));
  app.add_option("-o,--out", o.out, "the colour class file to write")->capture_default_str();
}

int runCalibrateColours(const CalibrateColoursOptions& o) {
  const auto [width, height] = parseSize(o.size, "--size");
  std::ifstream in(o.frame, std::ios::binary);
  const std::vector<std::uint8_t> uyvy((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t expected = std::size_t(width) * std::size_t(height) * 2;
  if (uyvy.size() != expected)
    throw InputError(o.frame, "size", std::to_string(uyvy.size()) + " bytes, but " + o.size + " UYVY is " + std::to_string(expected));
  std::vector<perception::ColourClass> classes;
  for (const std::string& spec : o.classes) {
    const std::size_t eq = spec.find('=');
    int x = 0, y = 0, w = 0, h = 0;
    char tail = 0;
    if (eq == std::string::npos || eq == 0 || std::sscanf(spec.c_str() + eq + 1, "%d,%d,%d,%d%c", &x, &y, &w, &h, &tail) != 4)
      throw InputError("--class", spec, "must be NAME=X,Y,W,H");
    const std::string name = spec.substr(0, eq);
    if (w <= 0 || h <= 0 || x < 0 || y < 0 || x + w > width || y + h > height)
      throw InputError("--class", name, "the rectangle must lie inside the " + o.size + " frame");
    std::vector<std::array<std::uint8_t, 3>> pixels;
    for (int row = y; row < y + h; ++row)
      for (int col = x; col < x + w; ++col) {
        const std::uint8_t* pair = &uyvy[(std::size_t(row) * std::size_t(width) + std::size_t(col & ~1)) * 2];  // U Y0 V Y1
        pixels.push_back({pair[col & 1 ? 3 : 1], pair[0], pair[2]});
      }
    classes.push_back(perception::sampleColourClass(name, pixels, o.margin));
    const perception::ColourClass& c = classes.back();
    std::printf("%-16s Y %3d-%3d  U %3d-%3d  V %3d-%3d  (%zu pixels)\n", name.c_str(), c.low[0], c.high[0], c.low[1], c.high[1],
                c.low[2], c.high[2], pixels.size());
  }
  if (classes.size() > std::size_t(perception::kMaxColourClasses)) throw InputError("--class", "count", "at most 8 classes");
  perception::saveColourClasses(o.out, classes);
  std::printf("wrote %s\n", o.out.c_str());
  return 0;
}

}  // namespace sensable::tools
