// View matching: FLANN best-bin-first with the ratio test and a RANSAC homography picks
// the view an image shows, and recovers the warp between them (cv::SIFT features).
#include <catch2/catch.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <random>

#include "engine/init/view_matching.h"

using namespace sensable;

namespace {

// A textured image: random blobs and lines, blurred.
cv::Mat texture(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> x(0, 399), y(0, 299), r(3, 25), g(0, 255);
  cv::Mat img(300, 400, CV_8U, cv::Scalar(128));
  for (int i = 0; i < 120; ++i) cv::circle(img, {x(rng), y(rng)}, r(rng), cv::Scalar(g(rng)), cv::FILLED);
  for (int i = 0; i < 40; ++i) cv::line(img, {x(rng), y(rng)}, {x(rng), y(rng)}, cv::Scalar(g(rng)), 2);
  cv::GaussianBlur(img, img, {3, 3}, 0.8);
  return img;
}

init::Features siftOf(const cv::Mat& img) {
  const cv::Ptr<cv::SIFT> sift = cv::SIFT::create(500);
  std::vector<cv::KeyPoint> keys;
  cv::Mat desc;
  sift->detectAndCompute(img, cv::noArray(), keys, desc);
  init::Features f;
  f.descriptors.resize(desc.rows, 128);
  for (int i = 0; i < desc.rows; ++i) {
    f.points.emplace_back(keys[std::size_t(i)].pt.x, keys[std::size_t(i)].pt.y);
    for (int k = 0; k < 128; ++k) f.descriptors(i, k) = desc.at<float>(i, k);
  }
  return f;
}

}  // namespace

TEST_CASE("view matching picks the view an image shows and recovers the homography between them", "[init]") {
  const cv::Mat a = texture(1), b = texture(2), c = texture(3);
  // The image: view b turned by 20 degrees, scaled by 1.3 and moved.
  cv::Mat truth = cv::getRotationMatrix2D({200, 150}, 20, 1.3);
  truth.at<double>(0, 2) += 15;
  cv::Mat image;
  cv::warpAffine(b, image, truth, b.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  init::ViewMatcher matcher({siftOf(a), siftOf(b), siftOf(c)});
  const init::ViewMatch m = matcher.match(siftOf(image));
  INFO("inliers per view: " << m.inliers_per_view[0] << ", " << m.inliers_per_view[1] << ", " << m.inliers_per_view[2] << "; " << m.why);
  REQUIRE(m.view == 1);
  CHECK(m.inliers.size() > 60);
  CHECK(m.inliers_per_view[0] < int(m.inliers.size()) / 4);
  CHECK(m.inliers_per_view[2] < int(m.inliers.size()) / 4);
  // The homography moves the view's middle and corners where the warp does.
  for (const auto& [px, py] : {std::pair{200.0, 150.0}, std::pair{100.0, 80.0}, std::pair{300.0, 220.0}}) {
    const Eigen::Vector3d h = m.homography * Eigen::Vector3d(px, py, 1);
    const double tx = truth.at<double>(0, 0) * px + truth.at<double>(0, 1) * py + truth.at<double>(0, 2);
    const double ty = truth.at<double>(1, 0) * px + truth.at<double>(1, 1) * py + truth.at<double>(1, 2);
    CHECK(std::hypot(h.x() / h.z() - tx, h.y() / h.z() - ty) < 2.0);
  }
  // An image of none of the views, and one with hardly any features.
  const init::ViewMatch none = init::ViewMatcher({siftOf(a), siftOf(c)}).match(siftOf(b));
  CHECK(none.view == -1);
  CHECK_THAT(none.why, Catch::Contains("RANSAC inliers"));
  const init::ViewMatch blank = matcher.match(siftOf(cv::Mat(300, 400, CV_8U, cv::Scalar(90))));
  CHECK(blank.view == -1);
  CHECK_THAT(blank.why, Catch::Contains("too few image features"));
}

TEST_CASE("the ratio test compares with the nearest descriptor at another place, not another orientation of the same spot",
          "[init]") {
  // A view whose every keypoint comes twice at one place with slightly different
  // descriptors (as SIFT's extra orientations and neighbouring scales do), and an
  // image of the same keypoints with their own small differences: the two copies are
  // about equally near, which Lowe's plain test reads as ambiguity.
  const init::Features original = siftOf(texture(4));
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0, 6);
  auto perturbed = [&](const init::Features& f) {
    init::Features p = f;
    for (Eigen::Index i = 0; i < p.descriptors.size(); ++i) p.descriptors.data()[i] += noise(rng);
    return p;
  };
  const init::Features copy_a = perturbed(original), copy_b = perturbed(original), image = perturbed(original);
  init::Features view = copy_a;
  view.points.insert(view.points.end(), copy_b.points.begin(), copy_b.points.end());
  view.descriptors.resize(2 * original.descriptors.rows(), 128);
  view.descriptors.topRows(original.descriptors.rows()) = copy_a.descriptors;
  view.descriptors.bottomRows(original.descriptors.rows()) = copy_b.descriptors;
  init::MatchOptions plain;
  plain.neighbours = 2;  // the second-nearest, wherever it is
  const init::ViewMatch distinct = init::ViewMatcher({view}).match(image);
  const init::ViewMatch ambiguous = init::ViewMatcher({view}, plain).match(image);
  INFO(ambiguous.why);
  REQUIRE(distinct.view == 0);
  CHECK(int(distinct.inliers.size()) > int(original.points.size()) * 3 / 4);
  CHECK((ambiguous.view == -1 || ambiguous.inliers.size() * 4 < distinct.inliers.size()));
}
