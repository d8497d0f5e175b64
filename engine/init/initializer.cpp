#include "engine/init/initializer.h"

#include <spdlog/spdlog.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <Eigen/SVD>

#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "engine/core/cache_dir.h"
#include "engine/core/error.h"
#include "engine/init/view_cache.h"

namespace sensable::init {
namespace {

// A pixel distance for messages: "2.5 px".
std::string pxText(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f px", v);
  return text;
}

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Below this ratio of the smallest to the largest spread of the points, POSIT's
// scaled-orthographic step is ill-conditioned and the planar solver takes over.
constexpr double kPlanarSpread = 0.05;

InitResult failed(InitResult r, const std::string& why) {
  r.ok = false;
  r.why = "could not initialise: " + why;
  return r;
}

cv::Mat cameraMatrix(const geometry::CameraModel& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
}

double spreadRatio(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= double(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::Matrix3d>(scatter).singularValues();
  return s(0) > 0 ? std::sqrt(s(2) / s(0)) : 0;
}

Eigen::Isometry3d toIsometry(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d rotation;
  cv::cv2eigen(r, rotation);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  return pose;
}

// OpenCV's rotation and translation vectors of a pose, the inverse of toIsometry.
void toRvecTvec(const Eigen::Isometry3d& pose, cv::Mat& rvec, cv::Mat& tvec) {
  cv::Mat rotation;
  cv::eigen2cv(Eigen::Matrix3d(pose.linear()), rotation);
  cv::Rodrigues(rotation, rvec);
  tvec = (cv::Mat_<double>(3, 1) << pose.translation().x(), pose.translation().y(), pose.translation().z());
}

}  // namespace

struct Initializer::Impl {
  gpu::Context* context = nullptr;
  const render::Model* model = nullptr;  // for the verification renders; the caller keeps it alive
  std::unique_ptr<ModelViewRenderer> renderer;
  geometry::CameraModel camera;
  InitOptions options;
  bool textured = false;
  std::vector<ViewFeatures> views;
  std::unique_ptr<ViewMatcher> matcher;
  std::unique_ptr<Sift> sift;
  bool from_cache = false;
  std::string cache_path;

  ViewFeatures describe(const ModelView& view) {
    const SiftFeatures found = sift->detect(view.gray);
    ViewFeatures out;
    out.cam_T_obj = view.cam_T_obj;
    std::vector<Eigen::Index> keep;
    for (std::size_t i = 0; i < found.keypoints.size(); ++i) {
      const Eigen::Vector2f px(found.keypoints[i].x, found.keypoints[i].y);
      const Eigen::Vector3d p = liftToModel(view, camera, px);
      if (!p.allFinite()) continue;  // the background: not on the model
      out.features.points.push_back(px);
      out.points.push_back(p.cast<float>());
      keep.push_back(Eigen::Index(i));
    }
    out.features.descriptors.resize(Eigen::Index(keep.size()), 128);
    for (std::size_t i = 0; i < keep.size(); ++i) out.features.descriptors.row(Eigen::Index(i)) = found.descriptors.row(keep[i]).cast<float>();
    return out;
  }

  bool verify(InitResult& r, const Features& query);
  InitResult poseFromView(InitResult r, const ViewMatch& match, const Features& query);
};

// Renders the model at r's pose, matches the image's features to the render's near
// where they should be, and refines the pose on the matches it explains.
bool Initializer::Impl::verify(InitResult& r, const Features& query) {
  if (!renderer) renderer = std::make_unique<ModelViewRenderer>(*context, *model, camera);
  const cv::Mat k = cameraMatrix(camera), dist(camera.distortion, true);
  const double window2 = options.verify_window_px * options.verify_window_px;
  // One render: its features' model points are where they are whatever the pose, so
  // later rounds only project them again from the refined pose.
  const ViewFeatures rendered = describe(renderer->render(r.cam_T_obj));
  std::vector<cv::Point3f> model_points;
  for (const Eigen::Vector3f& p : rendered.points) model_points.emplace_back(p.x(), p.y(), p.z());
  for (int round = 0; round < options.verify_rounds; ++round) {
    std::vector<cv::Point2f> predicted;
    cv::Mat rvec, tvec;
    toRvecTvec(r.cam_T_obj, rvec, tvec);
    if (!model_points.empty()) cv::projectPoints(model_points, rvec, tvec, k, dist, predicted);
    std::vector<cv::Point3f> object;
    std::vector<cv::Point2f> pixels;
    for (std::size_t q = 0; q < query.points.size(); ++q) {
      float best = 1e30f, second = 1e30f;
      int best_index = -1;
      for (std::size_t v = 0; v < predicted.size(); ++v) {
        const double dx = predicted[v].x - query.points[q].x(), dy = predicted[v].y - query.points[q].y();
        if (dx * dx + dy * dy > window2) continue;
        const float d = (rendered.features.descriptors.row(Eigen::Index(v)) - query.descriptors.row(Eigen::Index(q))).squaredNorm();
        if (d < best) second = best, best = d, best_index = int(v);
        else second = std::min(second, d);
      }
      // A lone candidate must still look alike: a quarter of the descriptors' norm of 512.
      const bool accepted = best_index >= 0 && (second < 1e30f ? best < options.verify_ratio * options.verify_ratio * second : best < 128.0f * 128.0f);
      if (!accepted) continue;
      object.push_back(model_points[std::size_t(best_index)]);
      pixels.emplace_back(query.points[q].x(), query.points[q].y());
    }
    // Robust Levenberg-Marquardt: on the matches within the window, then within half
    // of it, then within inlier_px; the last pass only counts.
    std::vector<cv::Point3f> kept_object;
    std::vector<cv::Point2f> kept_pixels;
    double sum = 0;
    const double limits[4] = {options.verify_window_px, options.verify_window_px / 2, options.inlier_px, options.inlier_px};
    for (int pass = 0; pass < 4; ++pass) {
      const double limit = limits[pass];
      kept_object.clear(), kept_pixels.clear(), sum = 0;
      std::vector<cv::Point2f> projected;
      if (!object.empty()) cv::projectPoints(object, rvec, tvec, k, dist, projected);
      for (std::size_t i = 0; i < projected.size(); ++i) {
        const double e2 = std::pow(projected[i].x - pixels[i].x, 2) + std::pow(projected[i].y - pixels[i].y, 2);
        if (e2 > limit * limit) continue;
        kept_object.push_back(object[i]), kept_pixels.push_back(pixels[i]);
        sum += e2;
      }
      if (kept_object.size() < 6) {  // too few to refine on
        r.verified = int(kept_object.size());
        return false;
      }
      if (pass < 3) cv::solvePnPRefineLM(kept_object, kept_pixels, k, dist, rvec, tvec);
    }
    r.cam_T_obj = toIsometry(rvec, tvec);
    r.verified = int(kept_object.size());
    r.rms_px = std::sqrt(sum / double(kept_object.size()));
  }
  return r.verified >= options.min_verified;
}

Initializer::Initializer(gpu::Context& context, const render::Model& model, const geometry::CameraModel& camera, const InitOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  camera.validate("initialisation camera");
  if (model.bounds().empty) throw InputError(model.source.empty() ? "initialisation" : model.source, "model", "has no geometry");
  m.context = &context;
  m.model = &model;
  m.camera = camera;
  m.options = options;
  m.textured = !model.textures.empty();
  m.sift = std::make_unique<Sift>(context, camera.width, camera.height, options.sift);
  if (!m.textured) return;  // nothing SIFT could find: initialise() says so without rendering views
  if (options.cache_dir != "off") {
    const std::filesystem::path dir = options.cache_dir.empty() ? cacheRoot() / "init-views" : std::filesystem::path(options.cache_dir);
    m.cache_path = (dir / (viewCacheKey(model, camera, options.views, options.sift) + ".views")).string();
    if (auto cached = loadViewFeatures(m.cache_path)) {
      m.views = std::move(*cached);
      m.from_cache = true;
    }
  }
  if (!m.from_cache) {
    for (const ModelView& v : renderModelViews(context, model, camera, options.views)) m.views.push_back(m.describe(v));
    if (!m.cache_path.empty()) saveViewFeatures(m.cache_path, m.views);
  }
  std::vector<Features> features;
  for (const ViewFeatures& v : m.views) features.push_back(v.features);
  m.matcher = std::make_unique<ViewMatcher>(std::move(features), options.match);
}

Initializer::~Initializer() = default;

const std::vector<ViewFeatures>& Initializer::views() const { return impl_->views; }
bool Initializer::loadedFromCache() const { return impl_->from_cache; }
const std::string& Initializer::cachePath() const { return impl_->cache_path; }
void Initializer::setRegion(const InitOptions::Region& region) { impl_->options.region = region; }

InitResult Initializer::initialise(std::span<const std::uint8_t> gray) {
  const Impl& m = *impl_;
  if (!m.textured) {  // the reason, without running SIFT on the frame
    if (gray.size() != std::size_t(m.camera.width) * std::size_t(m.camera.height))
      throw InputError("initialisation", "image", std::to_string(gray.size()) + " bytes for a " + std::to_string(m.camera.width) + "x" +
                                                      std::to_string(m.camera.height) + " camera");
    return initialise(SiftFeatures{});
  }
  const auto t0 = Clock::now();
  const SiftFeatures features = impl_->sift->detect(gray);
  const double sift_ms = msSince(t0);
  InitResult r = initialise(features);
  r.sift_ms = sift_ms;
  return r;
}

InitResult Initializer::initialise(const SiftFeatures& image) {
  const Impl& m = *impl_;
  InitResult r;
  if (!m.textured) return failed(r, "the model has no texture, and SIFT needs one (sensable photo-texture makes one from a photo)");
  // The image's features, within the region when one is set.
  const InitOptions::Region& roi = m.options.region;
  Features query;
  std::vector<Eigen::Index> rows;
  for (std::size_t i = 0; i < image.keypoints.size(); ++i) {
    const SiftKeypoint& k = image.keypoints[i];
    if (roi.width > 0 && roi.height > 0 && (k.x < roi.x || k.y < roi.y || k.x >= roi.x + roi.width || k.y >= roi.y + roi.height)) continue;
    query.points.emplace_back(k.x, k.y);
    rows.push_back(Eigen::Index(i));
  }
  query.descriptors.resize(Eigen::Index(rows.size()), 128);
  for (std::size_t i = 0; i < rows.size(); ++i) query.descriptors.row(Eigen::Index(i)) = image.descriptors.row(rows[i]).cast<float>();
  r.image_features = int(rows.size());

  const auto t0 = Clock::now();
  const std::vector<ViewMatch> ranked = m.matcher->rank(query);
  r.match_ms = msSince(t0);
  if (ranked.front().view < 0) return failed(r, ranked.front().why);
  // The best-matched views in turn, until one gives a pose that verifies.
  InitResult first;
  for (std::size_t i = 0; i < ranked.size() && int(i) < std::max(1, m.options.views_tried); ++i) {
    InitResult attempt = impl_->poseFromView(r, ranked[i], query);
    if (attempt.ok) return attempt;
    if (i == 0) first = attempt;
  }
  return first;
}

InitResult Initializer::Impl::poseFromView(InitResult r, const ViewMatch& match, const Features& query) {
  Impl& m = *this;
  r.view = match.view;
  r.matches = int(match.inliers.size());
  const auto t1 = Clock::now();
  auto fail = [&](const std::string& why) {
    r.pose_ms = msSince(t1);
    return failed(r, why);
  };
  const ViewFeatures& view = m.views[std::size_t(match.view)];
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> pixels;
  for (const auto& [q, v] : match.inliers) {
    object.emplace_back(view.points[std::size_t(v)].x(), view.points[std::size_t(v)].y(), view.points[std::size_t(v)].z());
    pixels.emplace_back(query.points[std::size_t(q)].x(), query.points[std::size_t(q)].y());
  }
  const cv::Mat k = cameraMatrix(m.camera), dist(m.camera.distortion, true);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  // SQPnP asserts on some degenerate minimal sets (OpenCV 4.6): AP3P then takes over.
  bool found = false;
  for (const int method : {cv::SOLVEPNP_SQPNP, cv::SOLVEPNP_AP3P}) {
    if (object.size() < 4) break;
    try {
      inliers.clear();
      found = cv::solvePnPRansac(object, pixels, k, dist, rvec, tvec, false, 500, float(m.options.pnp_ransac_px), 0.99, inliers, method);
      break;
    } catch (const cv::Exception& e) {
      spdlog::debug("initialisation: PnP RANSAC ({}) failed: {}", method, e.what());
    }
  }
  if (!found || int(inliers.size()) < m.options.min_inliers) {
    return fail(std::to_string(found ? inliers.size() : 0) + " of " + std::to_string(object.size()) +
                         " matches agree on a pose (PnP RANSAC at " + pxText(m.options.pnp_ransac_px) + "); " +
                         std::to_string(m.options.min_inliers) + " are needed");
  }
  // The consistent correspondences, undistorted, for POSIT (a pinhole method).
  std::vector<cv::Point2f> chosen_px, undistorted;
  std::vector<Eigen::Vector3d> points;
  for (int i : inliers) {
    chosen_px.push_back(pixels[std::size_t(i)]);
    points.emplace_back(object[std::size_t(i)].x, object[std::size_t(i)].y, object[std::size_t(i)].z);
  }
  if (m.camera.hasDistortion()) cv::undistortPoints(chosen_px, undistorted, k, dist, cv::noArray(), k);
  else undistorted = chosen_px;
  std::vector<Eigen::Vector2d> image_points;
  for (const auto& p : undistorted) image_points.emplace_back(p.x, p.y);
  geometry::CameraModel pinhole = m.camera;
  pinhole.distortion.clear();
  if (spreadRatio(points) >= kPlanarSpread) {
    const PoseEstimate est = posit(points, image_points, pinhole, m.options.posit);
    if (!est.ok) return fail("POSIT: " + est.why);
    r.cam_T_obj = est.cam_T_obj;
    r.method = "posit";
  } else {
    r.method = "sqpnp";
  }
  // Candidate poses: POSIT's, or for nearly planar points (where its
  // scaled-orthographic start is ill-conditioned) the RANSAC's minimal-set pose and
  // both of IPPE's planar solutions, which differ by the plane's two-fold ambiguity.
  std::vector<Eigen::Isometry3d> candidates;
  if (r.method == "posit") {
    candidates.push_back(r.cam_T_obj);
  } else {
    std::vector<cv::Point3f> planar_object;
    for (const auto& p : points) planar_object.emplace_back(float(p.x()), float(p.y()), float(p.z()));
    candidates.push_back(toIsometry(rvec, tvec));  // LM can wander off on a handful of points: keep both
    cv::solvePnPRefineLM(planar_object, undistorted, k, cv::noArray(), rvec, tvec);
    candidates.push_back(toIsometry(rvec, tvec));
    std::vector<cv::Mat> rvecs, tvecs;
    try {
      cv::solvePnPGeneric(planar_object, undistorted, k, cv::noArray(), rvecs, tvecs, false, cv::SOLVEPNP_IPPE);
    } catch (const cv::Exception&) {
      rvecs.clear();  // not planar enough for IPPE: the RANSAC pose stands alone
    }
    for (std::size_t i = 0; i < rvecs.size(); ++i) {
      cv::solvePnPRefineLM(planar_object, undistorted, k, cv::noArray(), rvecs[i], tvecs[i]);
      candidates.push_back(toIsometry(rvecs[i], tvecs[i]));
    }
  }
  auto rmsOf = [&](const Eigen::Isometry3d& pose) {
    double sum = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d c = pose * points[i];
      if (!(c.z() > 0)) return std::numeric_limits<double>::infinity();
      sum += (Eigen::Vector2d(pinhole.fx * c.x() / c.z() + pinhole.cx, pinhole.fy * c.y() / c.z() + pinhole.cy) - image_points[i]).squaredNorm();
    }
    return std::sqrt(sum / double(points.size()));
  };
  std::sort(candidates.begin(), candidates.end(), [&](const auto& a, const auto& b) { return rmsOf(a) < rmsOf(b); });
  r.inliers = int(points.size());
  r.cam_T_obj = candidates.front();
  r.rms_px = rmsOf(candidates.front());
  // A loose gate: the verification that follows decides.
  if (!(r.rms_px <= 2 * m.options.pnp_ransac_px))
    return fail(std::isinf(r.rms_px) ? std::string("the pose puts matched points behind the camera")
                                     : "the pose leaves " + pxText(r.rms_px) + " RMS reprojection error (at most " +
                                           pxText(2 * m.options.pnp_ransac_px) + ")");
  if (m.options.verify_rounds > 0) {
    // Each candidate that explains the matches nearly as well is verified; the one a
    // render confirms best wins.
    InitResult best = r;
    best.verified = -1;
    for (const Eigen::Isometry3d& pose : candidates) {
      if (rmsOf(pose) > std::max(2 * r.rms_px, r.rms_px + 1)) break;
      InitResult trial = r;
      trial.cam_T_obj = pose;
      const bool ok = m.verify(trial, query);
      if (ok && trial.verified > best.verified) best = trial;
      else if (best.verified < 0 && trial.verified > r.verified) r.verified = trial.verified;
      if (best.verified >= 3 * m.options.min_verified) break;  // confirmed beyond doubt: spare the other renders
    }
    if (best.verified < 0)
      return fail("the pose did not verify: a render at it matches " + std::to_string(r.verified) + " image features within " +
                  pxText(m.options.inlier_px) + "; " + std::to_string(m.options.min_verified) + " are needed");
    r = best;
  }
  if (!(r.rms_px <= m.options.max_rms_px))
    return fail("the pose leaves " + pxText(r.rms_px) + " RMS reprojection error (at most " + pxText(m.options.max_rms_px) + ")");
  r.pose_ms = msSince(t1);
  r.ok = true;
  return r;
}

}  // namespace sensable::init
