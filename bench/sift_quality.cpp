#include "bench/sift_quality.h"

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include "engine/init/sift.h"

namespace sensable::bench {
namespace {

Eigen::Matrix3d aboutCentre(const Eigen::Matrix3d& m, double cx, double cy) {
  Eigen::Matrix3d to, from;
  to << 1, 0, cx, 0, 1, cy, 0, 0, 1;
  from << 1, 0, -cx, 0, 1, -cy, 0, 0, 1;
  return to * m * from;
}

cv::Mat warp(const cv::Mat& a, const Eigen::Matrix3d& h) {
  cv::Mat hm(3, 3, CV_64F), b;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) hm.at<double>(r, c) = h(r, c);
  cv::warpPerspective(a, b, hm, a.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  return b;
}

struct Detected {
  std::vector<eval::ScaledPoint> points;
  Eigen::MatrixXf descriptors;
};

Detected ours(init::Sift& sift, const cv::Mat& gray) {
  const init::SiftFeatures f = sift.detect({gray.data, gray.total()});
  Detected d;
  for (const auto& k : f.keypoints) d.points.push_back({k.x, k.y, k.size});
  d.descriptors = f.descriptors.cast<float>();
  return d;
}

Detected opencv(const cv::Mat& gray) {
  std::vector<cv::KeyPoint> keys;
  cv::Mat desc;
  cv::SIFT::create()->detectAndCompute(gray, cv::noArray(), keys, desc);
  Detected d;
  for (const auto& k : keys) d.points.push_back({k.pt.x, k.pt.y, k.size});
  d.descriptors.resize(desc.rows, 128);
  for (int i = 0; i < desc.rows; ++i)
    for (int j = 0; j < 128; ++j) d.descriptors(i, j) = desc.at<float>(i, j);
  return d;
}

}  // namespace

std::vector<HomographyPair> oxfordPairs(const cv::Mat& gray) {
  const double cx = (gray.cols - 1) / 2.0, cy = (gray.rows - 1) / 2.0;
  std::vector<HomographyPair> pairs;
  auto add = [&](const std::string& name, const Eigen::Matrix3d& h) { pairs.push_back({name, gray, warp(gray, h), h}); };
  const double t = 30 * M_PI / 180;
  Eigen::Matrix3d m;
  m << std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t), 0, 0, 0, 1;
  add("rotation 30 deg", aboutCentre(m, cx, cy));
  add("scale 0.5", aboutCentre(Eigen::Vector3d(0.5, 0.5, 1).asDiagonal(), cx, cy));
  add("scale 2", aboutCentre(Eigen::Vector3d(2, 2, 1).asDiagonal(), cx, cy));
  // A plane turned by about 40 degrees about the vertical axis, seen by a camera of
  // focal length equal to the image width: H = K R K^-1.
  const double f = gray.cols;
  Eigen::Matrix3d k, r;
  k << f, 0, cx, 0, f, cy, 0, 0, 1;
  r = Eigen::AngleAxisd(40 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  add("viewpoint 40 deg", k * r * k.inverse());
  HomographyPair blur{"blur sigma 2", gray, {}, Eigen::Matrix3d::Identity()};
  cv::GaussianBlur(gray, blur.b, {}, 2.0);
  pairs.push_back(blur);
  HomographyPair noise{"noise sigma 10", gray, gray.clone(), Eigen::Matrix3d::Identity()};
  cv::Mat n(gray.size(), CV_16S);
  cv::RNG rng(11);
  rng.fill(n, cv::RNG::NORMAL, 0, 10);
  cv::Mat sum;
  gray.convertTo(sum, CV_16S);
  sum += n;
  sum.convertTo(noise.b, CV_8U);
  pairs.push_back(noise);
  return pairs;
}

std::vector<PairScores> scoreSiftPairs(gpu::Context& context, const std::vector<HomographyPair>& pairs) {
  std::vector<PairScores> out;
  if (pairs.empty()) return out;
  init::Sift sift(context, pairs[0].a.cols, pairs[0].a.rows);
  for (const HomographyPair& p : pairs) {
    const Detected oa = ours(sift, p.a), ob = ours(sift, p.b), ca = opencv(p.a), cb = opencv(p.b);
    PairScores s;
    s.name = p.name;
    s.ours = eval::scoreFeatures(oa.points, oa.descriptors, p.a.cols, p.a.rows, ob.points, ob.descriptors, p.b.cols, p.b.rows, p.h);
    s.opencv = eval::scoreFeatures(ca.points, ca.descriptors, p.a.cols, p.a.rows, cb.points, cb.descriptors, p.b.cols, p.b.rows, p.h);
    s.ours_a = int(oa.points.size()), s.opencv_a = int(ca.points.size());
    out.push_back(s);
  }
  return out;
}

}  // namespace sensable::bench
