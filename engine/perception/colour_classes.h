#pragma once
// Marker colour classes for the overhead camera (thesis 4.2): each class is an
// inclusive box in YUV (BT.601 video range, as the camera sends it), "sampled a
// priori" from example pixels. Up to 8 classes, one mask bit each.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace sensable::perception {

struct ColourClass {
  std::string name;
  std::array<std::uint8_t, 3> low{0, 0, 0}, high{255, 255, 255};  // Y, U, V, inclusive
  bool contains(std::uint8_t y, std::uint8_t u, std::uint8_t v) const;
};

inline constexpr int kMaxColourClasses = 8;

// Reads a YAML threshold file:
//   classes:
//     robot_front: {y: [40, 120], u: [90, 130], v: [160, 230]}
// Refuses an empty class list, more than 8 classes, a class without all three
// channels, bounds outside [0, 255] or low above high, naming the file and field.
std::vector<ColourClass> loadColourClasses(const std::string& path);
void saveColourClasses(const std::string& path, const std::vector<ColourClass>& classes);

// One class from example pixels (Y, U, V triples): the box of their values grown by
// `margin` sigma of each channel, clipped to [0, 255]. Refuses an empty sample.
ColourClass sampleColourClass(const std::string& name, std::span<const std::array<std::uint8_t, 3>> pixels, double margin = 3.0);

}  // namespace sensable::perception
