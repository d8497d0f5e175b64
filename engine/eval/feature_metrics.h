#pragma once
// Keypoint detector and descriptor quality under a known homography, after the Oxford
// affine protocol (Mikolajczyk et al. 2005), with region overlap simplified to
// position and scale: a keypoint of image A and one of image B correspond when A's,
// mapped by H, lies within `position_px` of B's and their sizes agree within
// `scale_ratio` after H's local scale. Counts are over the keypoints each image
// shares with the other (those that map inside it).
#include <Eigen/Core>

#include <vector>

namespace sensable::eval {

struct ScaledPoint {
  float x = 0, y = 0, size = 0;
};

struct FeatureMatchOptions {
  double position_px = 2.5;
  double scale_ratio = 1.5;
};

struct FeatureScores {
  int common_a = 0, common_b = 0;  // keypoints inside the other image
  int correspondences = 0;         // one-to-one
  int correct_matches = 0;         // nearest-neighbour descriptor matches that are correspondences
  double repeatability = 0;        // correspondences / min(common_a, common_b)
  double matching_score = 0;       // correct_matches / min(common_a, common_b)
};

// `h` maps A's pixels to B's; descriptors are one row per keypoint (any length).
FeatureScores scoreFeatures(const std::vector<ScaledPoint>& a, const Eigen::MatrixXf& descriptors_a, int width_a, int height_a,
                            const std::vector<ScaledPoint>& b, const Eigen::MatrixXf& descriptors_b, int width_b, int height_b,
                            const Eigen::Matrix3d& h, const FeatureMatchOptions& options = {});

}  // namespace sensable::eval
