#include "engine/init/view_matching.h"

#include <flann/flann.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"

namespace sensable::init {

struct View {
  Features features;
  std::unique_ptr<flann::Index<flann::L2<float>>> index;
};

struct ViewMatcher::Impl {
  std::vector<View> views;
  MatchOptions options;
};

ViewMatcher::ViewMatcher(std::vector<Features> views, const MatchOptions& o) : impl_(std::make_unique<Impl>()) {
  if (!(o.ratio > 0 && o.ratio < 1)) throw InputError("view matching", "ratio", "must be in (0, 1)");
  if (o.trees < 1 || o.checks < 1 || o.min_inliers < 4 || o.neighbours < 2)
    throw InputError("view matching", "trees, checks, min_inliers, neighbours", "are too small");
  if (!(o.same_place_px >= 0)) throw InputError("view matching", "same_place_px", "must not be negative");
  impl_->options = o;
  for (std::size_t v = 0; v < views.size(); ++v) {
    View view;
    view.features = std::move(views[v]);
    const auto n = view.features.descriptors.rows();
    if (std::size_t(n) != view.features.points.size())
      throw InputError("view matching", "view " + std::to_string(v), "has a different number of points and descriptors");
    if (n >= 2) {
      const flann::Matrix<float> data(view.features.descriptors.data(), std::size_t(n), 128);
      view.index = std::make_unique<flann::Index<flann::L2<float>>>(data, flann::KDTreeIndexParams(o.trees));
      view.index->buildIndex();
    }
    impl_->views.push_back(std::move(view));
  }
}

ViewMatcher::~ViewMatcher() = default;

ViewMatch ViewMatcher::match(const Features& image) const { return rank(image).front(); }

namespace {

// One view against the image: the ratio test's matches, then the homography's inliers.
// `view.view` stays -1 when too few pass; `ratio_passed` counts the first stage.
struct ViewResult {
  ViewMatch match;
  int ratio_passed = 0;
};

ViewResult matchView(const View& view, int v, const Features& image, const flann::Matrix<float>& q, const MatchOptions& o) {
  ViewResult out;
  if (!view.index) return out;
  const auto queries = image.descriptors.rows();
  const std::size_t kn = std::size_t(o.neighbours);
  std::vector<int> indices(std::size_t(queries) * kn);
  std::vector<float> distances(std::size_t(queries) * kn);
  flann::Matrix<int> nn(indices.data(), std::size_t(queries), kn);
  flann::Matrix<float> dist(distances.data(), std::size_t(queries), kn);
  view.index->knnSearch(q, nn, dist, kn, flann::SearchParams(o.checks));
  std::vector<cv::Point2f> from, to;
  std::vector<std::pair<int, int>> pairs;
  for (Eigen::Index i = 0; i < queries; ++i) {
    const int* near = &indices[std::size_t(i) * kn];
    const float* d = &distances[std::size_t(i) * kn];
    const int j = near[0];
    // The ratio test's second neighbour is the nearest at another place in the view:
    // SIFT keeps several orientations and neighbouring scales of one spot, and those
    // say nothing about ambiguity. Squared L2 distances, so the test takes roots.
    std::size_t second = 1;
    while (second + 1 < kn && near[second] >= 0 &&
           (view.features.points[std::size_t(near[second])] - view.features.points[std::size_t(j)]).norm() < o.same_place_px)
      ++second;
    if (j < 0 || near[second] < 0 || !(std::sqrt(d[0]) < o.ratio * std::sqrt(d[second]))) continue;
    from.emplace_back(view.features.points[std::size_t(j)].x(), view.features.points[std::size_t(j)].y());
    to.emplace_back(image.points[std::size_t(i)].x(), image.points[std::size_t(i)].y());
    pairs.emplace_back(int(i), j);
  }
  out.ratio_passed = int(pairs.size());
  if (int(pairs.size()) < o.min_inliers) return out;
  std::vector<unsigned char> mask;
  const cv::Mat h = cv::findHomography(from, to, cv::RANSAC, o.ransac_px, mask, 2000, o.confidence);
  if (h.empty()) return out;
  for (std::size_t k = 0; k < mask.size(); ++k)
    if (mask[k]) out.match.inliers.push_back(pairs[k]);
  if (int(out.match.inliers.size()) < o.min_inliers) return out;
  out.match.view = v;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.match.homography(r, c) = h.at<double>(r, c);
  return out;
}

}  // namespace

std::vector<ViewMatch> ViewMatcher::rank(const Features& image) const {
  const MatchOptions& o = impl_->options;
  const auto queries = image.descriptors.rows();
  if (queries < o.min_inliers) {
    ViewMatch none;
    none.inliers_per_view.assign(impl_->views.size(), 0);
    none.why = "too few image features (" + std::to_string(queries) + ")";
    return {none};
  }
  Features query = image;  // FLANN takes a mutable matrix
  const flann::Matrix<float> q(query.descriptors.data(), std::size_t(queries), 128);
  // The views are independent, and searching them is most of initialisation's time.
  std::vector<ViewResult> results(impl_->views.size());
  cv::parallel_for_(cv::Range(0, int(results.size())), [&](const cv::Range& range) {
    for (int v = range.start; v < range.end; ++v) results[std::size_t(v)] = matchView(impl_->views[std::size_t(v)], v, image, q, o);
  });
  std::vector<ViewMatch> passed;
  std::vector<int> inliers_per_view;
  int most_matches = 0;
  for (ViewResult& r : results) {
    most_matches = std::max(most_matches, r.ratio_passed);
    inliers_per_view.push_back(int(r.match.inliers.size()));
    if (r.match.view >= 0) passed.push_back(std::move(r.match));
  }
  std::stable_sort(passed.begin(), passed.end(), [](const ViewMatch& a, const ViewMatch& b) { return a.inliers.size() > b.inliers.size(); });
  if (passed.empty()) {
    ViewMatch none;
    none.why = "no view reached " + std::to_string(o.min_inliers) + " RANSAC inliers (at most " + std::to_string(most_matches) +
               " matches passed the ratio test)";
    passed.push_back(std::move(none));
  }
  for (ViewMatch& m : passed) m.inliers_per_view = inliers_per_view;
  return passed;
}

}  // namespace sensable::init
