#pragma once
// A synthetic overhead-camera frame for tests and benchmarks: a noisy gray floor with
// coloured markers (discs and bars) and single-pixel speckles of marker colours, as
// UYVY and as the same pixels in (Y, U, V), chroma shared by each pixel pair.
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "engine/perception/colour_classes.h"

namespace sensable::bench {

struct OverheadFrame {
  int width = 0, height = 0;
  std::vector<std::uint8_t> uyvy;
  cv::Mat yuv;  // CV_8UC3
};

OverheadFrame syntheticOverheadFrame(int width, int height, unsigned seed);
// The marker classes the frame's colours fall in: red, green, blue.
std::vector<perception::ColourClass> syntheticMarkerClasses();

}  // namespace sensable::bench
