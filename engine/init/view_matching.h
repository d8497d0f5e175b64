#pragma once
// Matching an image's features against those of rendered model views (thesis §6.8
// steps D-F): per view a FLANN forest of randomised KD-trees searched best-bin-first
// with a bounded number of checks, Lowe's ratio test, then a RANSAC homography; the
// view with the most inliers wins. The features may come from any 128-D descriptor
// (our GPU SIFT, or cv::SIFT in tests).
#include <Eigen/Core>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace sensable::init {

struct Features {
  std::vector<Eigen::Vector2f> points;  // pixels
  Eigen::Matrix<float, Eigen::Dynamic, 128, Eigen::RowMajor> descriptors;  // one row per point
};

struct MatchOptions {
  int trees = 4;            // randomised KD-trees per view
  int checks = 64;          // leaves visited per query (best-bin-first bound)
  double ratio = 0.6;       // Lowe's test: nearest over second-nearest distance below this
  // The second-nearest is the nearest of `neighbours` found that lies at least
  // same_place_px from the nearest in the view (else the last of them).
  int neighbours = 4;
  double same_place_px = 2;
  double ransac_px = 5;     // RANSAC inlier threshold
  double confidence = 0.99;
  int min_inliers = 6;      // fewer: no view is chosen (the initialiser verifies what passes)
};

struct ViewMatch {
  int view = -1;                               // -1: none passed
  std::vector<std::pair<int, int>> inliers;    // (image feature, view feature)
  Eigen::Matrix3d homography = Eigen::Matrix3d::Identity();  // view pixels to image pixels
  std::vector<int> inliers_per_view;           // for every view, 0 where RANSAC failed
  std::string why;                             // when no view passed
};

class ViewMatcher {
 public:
  // Builds one index per view; InputError for a view whose points and descriptors differ in count.
  ViewMatcher(std::vector<Features> views, const MatchOptions& options = {});
  ~ViewMatcher();
  ViewMatcher(const ViewMatcher&) = delete;
  ViewMatcher& operator=(const ViewMatcher&) = delete;

  ViewMatch match(const Features& image) const;
  // Every view that passed, most inliers first; or one entry with view -1 and why.
  std::vector<ViewMatch> rank(const Features& image) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sensable::init
