#pragma once
// Test images: the real visp-images-data cube frame and procedural ones, plus the
// F1 edge-map comparison used against cv::Canny.
#include <opencv2/core.hpp>

#include <string>

#include "engine/image/frontend.h"

namespace sensable::test {

cv::Mat cubeFrame(int index = 0);              // 640x480 gray, from visp-images-data
cv::Mat texturedImage(int width, int height, unsigned seed = 7);  // BGR, dense texture
cv::Mat shapesImage(int width, int height);   // gray, blurred geometric shapes

// Copies a front-end result into a cv::Mat (deep copy) of the given type.
cv::Mat toMat(const image::ImageView& view, int type);

// F1 score of `edges` against `reference` (non-zero = edge), a match being an edge of
// the other map within `tolerance` pixels (Chebyshev distance).
double edgeF1(const cv::Mat& edges, const cv::Mat& reference, int tolerance = 1);

}  // namespace sensable::test
