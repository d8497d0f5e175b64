#pragma once
// SIFT quality against cv::SIFT on synthetic homography pairs made from one real image
// (the Oxford protocol's transformations: rotation, scale, viewpoint, blur, noise),
// scored by eval::scoreFeatures. Shared by the tests and `sensable bench init`.
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "engine/eval/feature_metrics.h"

namespace sensable::gpu {
class Context;
}

namespace sensable::bench {

struct HomographyPair {
  std::string name;
  cv::Mat a, b;         // 8-bit gray, the same size
  Eigen::Matrix3d h;    // a's pixels to b's
};

// Rotation by 30 degrees, scale 0.5 and 2, a 40-degree viewpoint change, blur
// (sigma 2) and noise (sigma 10 gray levels), each about the image centre.
std::vector<HomographyPair> oxfordPairs(const cv::Mat& gray);

struct PairScores {
  std::string name;
  eval::FeatureScores ours, opencv;
  int ours_a = 0, opencv_a = 0;  // keypoints found in a
};

std::vector<PairScores> scoreSiftPairs(gpu::Context& context, const std::vector<HomographyPair>& pairs);

}  // namespace sensable::bench
