#pragma once
// Automatic initialisation from one image (thesis §6.8 steps A-G): SIFT features of
// rendered model views, each lifted onto the model through the view's depth, are
// matched against the image's (FLANN best-bin-first, ratio test, RANSAC homography);
// the best view's matches give 2D-3D correspondences, cleaned by a PnP RANSAC (SQPnP)
// and solved by POSIT (nearly planar sets, which POSIT cannot take, by the RANSAC's
// pose and IPPE's two planar solutions), then refined by Levenberg-Marquardt, then verified and refined against a render at the pose
// found (step H). A result is either a verified pose or a reason.
#include <Eigen/Geometry>

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/geometry/camera.h"
#include "engine/init/model_views.h"
#include "engine/init/posit.h"
#include "engine/init/sift.h"
#include "engine/init/view_matching.h"
#include "engine/render/model.h"

namespace sensable::gpu {
class Context;
}

namespace sensable::init {

struct InitOptions {
  ViewSphere views;
  SiftOptions sift;
  MatchOptions match;
  PositOptions posit;
  double pnp_ransac_px = 4;   // outlier threshold of the PnP RANSAC over the lifted matches
  int min_inliers = 5;        // correspondences the first pose must explain (the verification decides)
  int min_verified = 24;      // matches with the render at the pose that it must explain
  double max_rms_px = 2.5;    // reprojection error of the final pose
  // Verification and refinement: the model is rendered at the pose found, and the
  // image's features are matched to the render's within this window (ratio test at
  // `verify_ratio` among the candidates there); the pose is refined on those matches
  // and reported only if at least min_verified of them agree within inlier_px.
  int verify_rounds = 3;
  int views_tried = 3;        // best-matched views tried in turn until one verifies
  double verify_window_px = 16;
  double verify_ratio = 0.8;
  double inlier_px = 2.5;
  // Where the views' features are cached, keyed by model, camera, views and SIFT
  // options: empty picks cacheRoot()/init-views, "off" disables the cache.
  std::string cache_dir;
  // Only these image pixels are matched (a region around a predicted position); empty: all.
  struct Region {
    int x = 0, y = 0, width = 0, height = 0;
  };
  Region region;
};

struct InitResult {
  bool ok = false;
  std::string why;  // when not ok: "could not initialise: ..."
  Eigen::Isometry3d cam_T_obj = Eigen::Isometry3d::Identity();
  int view = -1;           // the model view matched
  int image_features = 0;
  int matches = 0;         // homography inliers with the chosen view
  int inliers = 0;         // correspondences the pose explains
  double rms_px = 0;
  std::string method;      // "posit", or "sqpnp" for nearly planar correspondences
  int verified = 0;        // matches with the render at the final pose that it explains
  double sift_ms = 0, match_ms = 0, pose_ms = 0;
};

// One view's features with the model points they lie on.
struct ViewFeatures {
  Eigen::Isometry3d cam_T_obj = Eigen::Isometry3d::Identity();
  Features features;                    // pixels and descriptors
  std::vector<Eigen::Vector3f> points;  // model frame, one per feature
};

class Initializer {
 public:
  // Renders the views and extracts their features, or loads them from the cache; an
  // untextured model gets none, and every initialise() says why without running SIFT.
  // InputError for an invalid camera or an empty model.
  Initializer(gpu::Context& context, const render::Model& model, const geometry::CameraModel& camera, const InitOptions& options = {});
  ~Initializer();
  Initializer(const Initializer&) = delete;
  Initializer& operator=(const Initializer&) = delete;

  // A gray image of the camera's size (row-major). InputError for another size.
  InitResult initialise(std::span<const std::uint8_t> gray);
  // From features already extracted from such an image.
  InitResult initialise(const SiftFeatures& image);

  const std::vector<ViewFeatures>& views() const;
  bool loadedFromCache() const;
  // The cache file used (empty with the cache off).
  const std::string& cachePath() const;
  void setRegion(const InitOptions::Region& region);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sensable::init
