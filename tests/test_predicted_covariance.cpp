// The predicted pose covariance against the tracker: rendered, noisy frames from
// viewpoints that differ in distance, angle and occlusion are tracked, and the
// prediction must order the viewpoints as the measured errors do (issue 24: a
// Spearman rank correlation of 0.7 or more).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include "bench/visibility_cases.h"
#include "engine/render/scene.h"
#include "engine/visibility/predicted_covariance.h"
#include "tests/support/gpu_test.h"
#include "tests/support/tracker_run.h"

using namespace sensable;
using namespace sensable::visibility;

namespace {

// Ranks from 1, ties sharing their mean rank.
std::vector<double> ranks(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> rank(values.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && values[order[j + 1]] == values[order[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = (double(i) + double(j)) / 2 + 1;
    i = j + 1;
  }
  return rank;
}

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = double(a.size());
  const double mean_a = std::accumulate(a.begin(), a.end(), 0.0) / n, mean_b = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += (a[i] - mean_a) * (b[i] - mean_b);
    aa += (a[i] - mean_a) * (a[i] - mean_a);
    bb += (b[i] - mean_b) * (b[i] - mean_b);
  }
  return ab / std::sqrt(aa * bb);
}

}  // namespace

TEST_CASE("Spearman rank correlation: ties share a rank, and an order-preserving map keeps 1", "[visibility]") {
  CHECK(ranks({3, 1, 2, 1}) == std::vector<double>{4, 1.5, 3, 1.5});
  const std::vector<double> x{0.1, 0.5, 0.2, 3, 0.7};
  std::vector<double> y;
  for (double v : x) y.push_back(std::exp(v));
  CHECK(pearson(ranks(x), ranks(y)) == Approx(1));
  CHECK(pearson(ranks(x), ranks({5, 4, 3, 2, 1})) < 0);
}

GPU_TEST_CASE("the predicted translation deviation ranks viewpoints as the tracker's errors do", "[visibility][gpu][tracker]") {
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/table_top.json");
  const int target = scene.findObject("cube");
  REQUIRE(target >= 0);
  // 40 tripod views of the ViSP cube on the table, 0.2 to 1.2 m away, 5 to 60 degrees
  // up, some with a forearm-sized box on the line of sight. The tracker knows where the
  // box and the rest of the scene are (known occluders), as the prediction does.
  bench::ViewpointCases cases;
  cases.seed = 3;
  cases.min_distance = 2.8;
  cases.max_distance = 16;
  cases.aim_jitter = 0.15;  // the cube stays in the image
  cases.arm_probability = 0.4;
  const render::Model arm = bench::armModel();
  CovariancePredictor predictor(scene);
  cases.arm_model = predictor.addExtraModel(arm);
  const std::vector<Viewpoint> views = bench::randomViewpoints(scene, target, 40, cases);
  VisibilityQuery query;
  query.camera = bench::visibilityCamera();
  query.target = target;
  const std::vector<PredictedCovariance> predicted = predictor.evaluate(query, views);

  // Each frame's fit alone, restarted from the true pose on a fresh noisy frame: the
  // trials of one fit that the information matrix describes. A track, frame after
  // frame, would random-walk along weakly constrained motions instead.
  track::TrackerConfig config;
  config.use_filter = false;
  constexpr int kFrames = 12;
  constexpr double kNoise = 8;  // grey levels
  // The error of the cube's centre, the point the prediction describes.
  const render::Bounds bounds = scene.models[std::size_t(scene.objects[std::size_t(target)].model)].bounds();
  const Eigen::Vector3d centre = ((bounds.min + bounds.max) / 2).cast<double>();
  std::vector<double> measured, predicted_rms;
  std::printf("view  distance  arm  nodes  predicted t (mm)  tracked t RMS (mm)\n");
  for (std::size_t v = 0; v < views.size(); ++v) {
    const Eigen::Isometry3d world_T_cam = views[v].cam_T_world.inverse();
    std::vector<render::CameraSample> samples;
    for (int f = 0; f < kFrames; ++f) samples.push_back({f / 30.0, world_T_cam});
    const auto place_arm = [&](std::size_t, std::vector<render::Instance>& instances) {
      for (const ExtraInstance& e : views[v].extra) instances.push_back({-1, e.world_T_model, 999});
    };
    const std::vector<test::TrackedFrame> frames =
        test::runTracker(scene, {"cube"}, samples, query.camera, config, kNoise, place_arm, &arm, true, 1, true);
    double squared = 0;
    bool lost = false;  // then the pose it reports means nothing: the worst error of all
    for (int f = 0; f < kFrames; ++f) {
      const track::ObjectResult& result = frames[std::size_t(f)].results[0];
      lost |= result.state == track::TrackState::Lost;
      squared += (result.cam_T_obj * centre - frames[std::size_t(f)].truth[0] * centre).squaredNorm();
    }
    measured.push_back(lost ? std::numeric_limits<double>::infinity() : std::sqrt(squared / kFrames));
    predicted_rms.push_back(predicted[v].translation_rms);
    std::printf("%4zu  %7.3f m  %3s  %5d  %16.3f  %18.3f\n", v, frames[0].truth[0].translation().norm(),
                views[v].extra.empty() ? "no" : "yes", predicted[v].visible_nodes, predicted_rms.back() * 1000, measured.back() * 1000);
  }
  std::vector<double> worst;
  for (const PredictedCovariance& p : predicted) worst.push_back(p.translation_sd);
  const double rho = pearson(ranks(predicted_rms), ranks(measured));
  std::printf("Spearman rank correlation with the tracked translation error over %zu viewpoints: %.3f for the predicted RMS, "
              "%.3f for the worst-direction deviation\n",
              views.size(), rho, pearson(ranks(worst), ranks(measured)));
  CHECK(rho >= 0.7);
}
