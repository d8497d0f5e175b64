// Automatic initialisation from rendered model views: random poses of textured
// objects in cluttered, noisy renders, the feature cache, and the refusals.
#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>

#include "bench/init_trials.h"
#include "engine/core/error.h"
#include "engine/eval/pose_metrics.h"
#include "engine/geometry/pose_io.h"
#include "engine/init/initializer.h"
#include "engine/init/photo_texture.h"
#include "engine/render/model_loaders.h"
#include "engine/render/save_gltf.h"
#include "engine/render/scene.h"
#include "engine/track/tracker.h"
#include "tests/support/files.h"
#include "tests/support/gpu_test.h"

using namespace sensable;

namespace {

std::string scene(const std::string& name) { return std::string(SENSABLE_SCENES_DIR) + "/" + name; }

void report(const bench::InitTrials& r) {
  for (std::size_t i = 0; i < r.trials.size(); ++i) {
    const bench::InitTrial& t = r.trials[i];
    UNSCOPED_INFO("trial " << i << ": " << (t.correct ? "right" : t.ok ? "WRONG" : "refused") << " at " << t.distance_m << " m, "
                           << t.translation_error_mm << " mm, " << t.rotation_error_deg << " deg, view " << t.result.view << ", "
                           << t.result.matches << " matches of " << t.result.image_features << " features, " << t.result.inliers
                           << " inliers, " << t.result.verified << " verified, " << t.result.method << " " << t.result.why);
  }
}

// The first `trials` cameras of a standard case (the bench runs 100).
bench::InitTrials trials(bench::InitTrialOptions o, int count) {
  o.trials = count;
  o.init.cache_dir = "off";
  return bench::runInitTrials(test::context(), o);
}

}  // namespace

GPU_TEST_CASE("initialisation finds the brick stairs from random cameras in noisy renders", "[init][gpu]") {
  const bench::InitTrials r = trials(bench::stairsTrials(), 12);
  report(r);
  CHECK(r.correct() >= 10);  // the repeated brick is the harder case; bench init runs 100 cameras
  CHECK(r.reported() == r.correct());  // never a wrong pose reported as success
}

GPU_TEST_CASE("initialisation finds a printed box among the clutter on a table", "[init][gpu]") {
  const bench::InitTrials r = trials(bench::boxTrials(), 12);
  report(r);
  CHECK(r.correct() >= 11);
  CHECK(r.reported() == r.correct());
}

GPU_TEST_CASE("initialisation refuses, with a reason, a blank image and an untextured model", "[init][gpu]") {
  const geometry::CameraModel camera{320, 240, 300, 300, 159.5, 119.5, {}};
  const render::Scene brick = render::loadScene(scene("stairs_brick.json"));
  init::InitOptions options;
  options.cache_dir = "off";
  options.views.views = 4;
  init::Initializer textured(test::context(), brick.models[std::size_t(brick.objects[0].model)], camera, options);
  const init::InitResult blank = textured.initialise(std::vector<std::uint8_t>(320 * 240, 90));
  CHECK_FALSE(blank.ok);
  CHECK_THAT(blank.why, Catch::StartsWith("could not initialise: too few image features"));
  CHECK_THROWS_AS(textured.initialise(std::vector<std::uint8_t>(100, 0)), InputError);

  const render::Scene white = render::loadScene(scene("stairs_white.json"));
  init::Initializer plain(test::context(), white.models[std::size_t(white.objects[0].model)], camera, options);
  std::vector<std::uint8_t> noise(320 * 240);
  for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = std::uint8_t((i * 2654435761u) >> 24);
  const init::InitResult untextured = plain.initialise(noise);
  CHECK_FALSE(untextured.ok);
  CHECK_THAT(untextured.why, Catch::Contains("no texture"));
  CHECK(plain.views().empty());  // nothing rendered for a model SIFT cannot see
  CHECK_THROWS_AS(plain.initialise(std::vector<std::uint8_t>(100, 0)), InputError);
}

GPU_TEST_CASE("model-view features are cached on disk and rebuilt when the file is damaged", "[init][gpu]") {
  const geometry::CameraModel camera{320, 240, 300, 300, 159.5, 119.5, {}};
  const render::Scene box = render::loadScene(scene("cereal_box.json"));
  const render::Model& model = box.models[std::size_t(box.objects[std::size_t(box.findObject("cereal_box"))].model)];
  init::InitOptions options;
  options.cache_dir = test::tempDir() + "/init-cache";
  options.views.views = 3;
  std::filesystem::remove_all(options.cache_dir);
  init::Initializer first(test::context(), model, camera, options);
  CHECK_FALSE(first.loadedFromCache());
  REQUIRE(std::filesystem::exists(first.cachePath()));
  init::Initializer second(test::context(), model, camera, options);
  CHECK(second.loadedFromCache());
  REQUIRE(second.views().size() == first.views().size());
  for (std::size_t v = 0; v < first.views().size(); ++v) {
    CHECK(second.views()[v].points.size() == first.views()[v].points.size());
    CHECK(second.views()[v].points.size() > 20);
    CHECK(second.views()[v].features.descriptors == first.views()[v].features.descriptors);
    CHECK(second.views()[v].cam_T_obj.isApprox(first.views()[v].cam_T_obj));
  }
  // Another camera is another key; a truncated file is rebuilt, not trusted.
  geometry::CameraModel other = camera;
  other.fx = 310;
  CHECK_FALSE(init::Initializer(test::context(), model, other, options).loadedFromCache());
  std::filesystem::resize_file(first.cachePath(), 100);
  init::Initializer third(test::context(), model, camera, options);
  CHECK_FALSE(third.loadedFromCache());
  CHECK(third.views()[0].points.size() == first.views()[0].points.size());
}

GPU_TEST_CASE("the real cube: photo texture from frame 0, initialisation within 1 cm and 5 deg, tracking to the end", "[init][gpu][real]") {
  const std::string dir = "/usr/share/visp-images-data/ViSP-images/mbt/";
  const geometry::CameraModel camera = geometry::loadCamera(dir + "cube.xml", 640, 480);
  const Eigen::Isometry3d truth = geometry::loadPose(dir + "cube.0.pos");
  const cv::Mat frame0 = cv::imread(dir + "cube/image0000.pgm", cv::IMREAD_GRAYSCALE);
  REQUIRE(frame0.cols == 640);
  const std::vector<std::uint8_t> photo(frame0.data, frame0.data + frame0.total());
  const init::PhotoTextured textured = init::photoTexture(test::context(), render::loadModel(dir + "cube.cao"), camera, photo, 1, truth);
  CHECK(textured.seen_triangles == 6);  // three faces, two triangles each
  CHECK(textured.unseen_triangles == 6);
  // Through a glTF file and back, as the tool ships it.
  const std::string path = test::tempDir() + "/cube_textured.gltf";
  render::saveGltf(textured.model, path);
  const render::Model model = render::loadModel(path);
  REQUIRE(model.textures.size() == 1);

  init::InitOptions options;
  options.cache_dir = "off";
  options.views.views = 16;
  options.views.min_elevation_deg = -80, options.views.max_elevation_deg = 80;
  options.views.fill = 0.3;  // the cube spans about a third of the frame
  init::Initializer initializer(test::context(), model, camera, options);
  const init::InitResult r = initializer.initialise(photo);
  INFO(r.why << " view " << r.view << ", " << r.matches << " matches, " << r.verified << " verified, " << r.rms_px << " px");
  REQUIRE(r.ok);
  CHECK(eval::translationError(r.cam_T_obj, truth) < 0.01);
  CHECK(eval::rotationErrorDeg(r.cam_T_obj, truth) < 5);

  track::TrackerConfig config;
  config.camera = camera;
  track::Tracker tracker(test::context(), config, {{"cube", render::loadModel(dir + "cube.cao"), r.cam_T_obj}});
  int lost = 0, frames = 0;
  for (;; ++frames) {
    char name[32];
    std::snprintf(name, sizeof name, "cube/image%04d.pgm", frames);
    const cv::Mat gray = cv::imread(dir + name, cv::IMREAD_GRAYSCALE);
    if (gray.empty()) break;
    lost += tracker.track({gray.data, gray.total()}, frames / 30.0)[0].state == track::TrackState::Lost;
  }
  CHECK(frames == 218);
  CHECK(lost == 0);
}
