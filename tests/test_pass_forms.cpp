// Pass forms chosen by measurement: the choice rule, the cache beside the pipeline
// cache (signature, corruption, several writers), and the front end's two lane
// layouts, which must give the same bytes.
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "engine/core/error.h"
#include "engine/gpu/pass_forms.h"
#include "engine/image/frontend.h"
#include "tests/support/files.h"
#include "tests/support/gpu_test.h"
#include "tests/support/images.h"

using namespace sensable;
namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::path(test::tempDir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string readAll(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), {}};
}

// An I420 frame with distortion, RGBA and a width that is not a multiple of 32: every
// block-grid pass runs, and the right border falls inside a block.
image::FrontendConfig everyPassConfig(int w, int h) {
  image::FrontendConfig cfg;
  cfg.width = w;
  cfg.height = h;
  cfg.format = image::PixelFormat::I420;
  geometry::CameraModel cam;
  cam.width = w;
  cam.height = h;
  cam.fx = cam.fy = 0.9 * w;
  cam.cx = w / 2.0 - 2.5;
  cam.cy = h / 2.0 + 1.5;
  cam.distortion = {-0.25, 0.08, 0.001, -0.0005};
  cfg.camera = cam;
  cfg.outputs = image::kOutputGray | image::kOutputUndistorted | image::kOutputSmoothed | image::kOutputGradient |
                image::kOutputEdges | image::kOutputRgba;
  cfg.frames_in_flight = 1;
  return cfg;
}

std::vector<std::uint8_t> i420Of(const cv::Mat& bgr) {
  cv::Mat i420;
  cv::cvtColor(bgr, i420, cv::COLOR_BGR2YUV_I420);
  return {i420.data, i420.data + i420.total()};
}

// The rows of a result view as one byte string (padding left out).
std::string pixels(const image::ImageView& v) {
  std::string out;
  for (int y = 0; y < v.height; ++y)
    out.append(reinterpret_cast<const char*>(v.row(y)), static_cast<std::size_t>(v.width) * v.bytes_per_pixel);
  return out;
}

}  // namespace

TEST_CASE("the fastest form is the one with the lowest median", "[pass_forms]") {
  // Form 1 has the lower median although its mean is higher (one slow outlier).
  const gpu::MeasuredForm m = gpu::fastestForm({{2.0, 2.1, 1.9, 2.0, 2.2}, {1.5, 1.4, 9.0, 1.6, 1.5}});
  CHECK(m.form == 1);
  REQUIRE(m.median_ms.size() == 2);
  CHECK(m.median_ms[0] == Approx(2.0));
  CHECK(m.median_ms[1] == Approx(1.5));
  CHECK(gpu::fastestForm({{3.0, 1.0}, {2.0, 2.0}, {1.0, 3.0}}).form == 0);  // a tie goes to the first
  CHECK(gpu::fastestForm({{4.0}, {5.0}, {0.5}}).form == 2);
  CHECK_THROWS_AS(gpu::fastestForm({{1.0}, {}}), Error);
  CHECK_THROWS_AS(gpu::fastestForm({}), Error);
}

TEST_CASE("SENSABLE_PASS_FORMS overrides only the default policy", "[pass_forms]") {
  unsetenv("SENSABLE_PASS_FORMS");
  CHECK(gpu::effectiveFormPolicy(gpu::FormPolicy::Cached) == gpu::FormPolicy::Cached);
  setenv("SENSABLE_PASS_FORMS", "second", 1);
  CHECK(gpu::effectiveFormPolicy(gpu::FormPolicy::Cached) == gpu::FormPolicy::Second);
  CHECK(gpu::effectiveFormPolicy(gpu::FormPolicy::First) == gpu::FormPolicy::First);  // set in code: kept
  setenv("SENSABLE_PASS_FORMS", "remeasure", 1);
  CHECK(gpu::effectiveFormPolicy(gpu::FormPolicy::Cached) == gpu::FormPolicy::Remeasure);
  setenv("SENSABLE_PASS_FORMS", "fastest", 1);
  CHECK_THROWS_WITH(gpu::effectiveFormPolicy(gpu::FormPolicy::Cached),
                    "SENSABLE_PASS_FORMS: fastest: expected cached, remeasure, first or second");
  unsetenv("SENSABLE_PASS_FORMS");
}

TEST_CASE("measured pass forms are kept per device signature and survive bad files", "[pass_forms]") {
  const fs::path file = freshDir("pass_forms_cache") / "pass-forms-1-2.json";
  const std::map<std::string, gpu::MeasuredForm> choices{{"sobel", {1, {2.5, 1.25}}}, {"canny_nms", {0, {0.5, 0.75}}}};
  {
    gpu::PassFormCache cache(file, "device A; driver 1; cpu X");
    CHECK(cache.lookup("frontend gray8 64x48").empty());
    cache.store("frontend gray8 64x48", choices);
  }
  REQUIRE(fs::exists(file));
  const auto again = gpu::PassFormCache(file, "device A; driver 1; cpu X").lookup("frontend gray8 64x48");
  REQUIRE(again.size() == 2);
  CHECK(again.at("sobel").form == 1);
  CHECK(again.at("sobel").median_ms == std::vector<double>{2.5, 1.25});
  CHECK(again.at("canny_nms").form == 0);
  // Another driver build or CPU: measured afresh.
  CHECK(gpu::PassFormCache(file, "device A; driver 2; cpu X").lookup("frontend gray8 64x48").empty());
  CHECK(gpu::PassFormCache(file, "device A; driver 1; cpu Y").lookup("frontend gray8 64x48").empty());

  SECTION("two writers keep each other's groups") {
    gpu::PassFormCache first(file, "device A; driver 1; cpu X"), second(file, "device A; driver 1; cpu X");
    first.store("frontend i420 640x480", {{"sobel", {0, {1.0, 2.0}}}});
    second.store("frontend i420 1024x768", {{"sobel", {1, {3.0, 2.0}}}});
    const gpu::PassFormCache reader(file, "device A; driver 1; cpu X");
    CHECK(reader.lookup("frontend gray8 64x48").size() == 2);
    CHECK(reader.lookup("frontend i420 640x480").at("sobel").form == 0);
    CHECK(reader.lookup("frontend i420 1024x768").at("sobel").form == 1);
  }
  SECTION("a corrupt or inconsistent file is ignored, then replaced") {
    for (const std::string& bad :
         {std::string("{\"schema\": \"sensable-pass-forms/1\", \"signature\""), std::string("\x01\x02 not json"),
          std::string(R"({"schema": "sensable-pass-forms/1", "signature": "device A; driver 1; cpu X",
                          "groups": {"g": {"sobel": {"form": 3, "median_ms": [1.0, 2.0]}}}})"),
          std::string(R"({"schema": "sensable-pass-forms/1", "signature": "device A; driver 1; cpu X",
                          "groups": {"g": {"sobel": {"form": "down"}}}})")}) {
      { std::ofstream(file, std::ios::binary | std::ios::trunc) << bad; }
      gpu::PassFormCache cache(file, "device A; driver 1; cpu X");
      CHECK(cache.lookup("g").empty());
      cache.store("g", choices);
      CHECK(gpu::PassFormCache(file, "device A; driver 1; cpu X").lookup("g").size() == 2);
    }
  }
  SECTION("without a file the choices live in memory") {
    gpu::PassFormCache memory({}, "device A; driver 1; cpu X");
    memory.store("g", choices);
    CHECK(memory.lookup("g").size() == 2);
    CHECK(memory.file().empty());
  }
}

GPU_TEST_CASE("both lane layouts of every front-end pass give the same bytes", "[pass_forms][frontend]") {
  const int w = 200, h = 120;  // 200 = 6 * 32 + 8: the last block of each row is cut
  const std::vector<std::uint8_t> frame = i420Of(test::texturedImage(w, h, 5));
  std::vector<std::array<std::string, 6>> results;
  for (const gpu::FormPolicy forced : {gpu::FormPolicy::First, gpu::FormPolicy::Second}) {
    image::FrontendConfig cfg = everyPassConfig(w, h);
    cfg.pass_forms = forced;
    image::Frontend fe(test::context(), cfg);
    const auto& forms = fe.passForms();
    REQUIRE(forms.size() == 7);
    for (const auto& [pass, m] : forms) {
      INFO(pass);
      CHECK(m.form == (forced == gpu::FormPolicy::Second ? 1 : 0));
      CHECK(m.median_ms.empty());  // forced, not measured
    }
    const auto out = fe.process(frame);
    results.push_back({pixels(out.gray), pixels(out.undistorted), pixels(out.smoothed), pixels(out.gradient),
                       pixels(out.edges), pixels(out.rgba)});
  }
  const char* names[] = {"gray", "undistorted", "smoothed", "gradient", "edges", "rgba"};
  for (std::size_t i = 0; i < 6; ++i) {
    INFO(names[i]);
    CHECK_FALSE(results[0][i].empty());
    CHECK(results[0][i] == results[1][i]);
  }
  // Not a blank image: the comparison above would then prove nothing.
  CHECK(std::count(results[0][4].begin(), results[0][4].end(), char(255)) > 500);
}

GPU_TEST_CASE("a forced lane layout names only the passes the front end runs", "[pass_forms][frontend]") {
  image::FrontendConfig cfg;  // gray, no distortion, no RGBA: no conversion and no undistortion pass
  cfg.width = 64;
  cfg.height = 48;
  cfg.pass_forms = gpu::FormPolicy::Second;
  image::Frontend fe(test::context(), cfg);
  std::vector<std::string> passes;
  for (const auto& [pass, m] : fe.passForms()) passes.push_back(pass);
  CHECK(passes == std::vector<std::string>{"canny_edges", "canny_nms", "gaussian_columns", "gaussian_rows", "sobel"});
}

GPU_TEST_CASE("the front end measures its lane layouts once and then reads them from the cache",
              "[pass_forms][frontend]") {
  unsetenv("SENSABLE_PASS_FORMS");
  const fs::path dir = freshDir("pass_forms_frontend");
  gpu::ContextOptions options;
  options.pipeline_cache_dir = dir.string();
  options.validation = true;
  gpu::Context ctx(options);
  const image::FrontendConfig cfg = everyPassConfig(96, 64);
  std::map<std::string, gpu::MeasuredForm> measured;
  {
    image::Frontend fe(ctx, cfg);
    measured = fe.passForms();
  }
  REQUIRE(measured.size() == 7);  // every block-grid pass of this configuration
  for (const auto& [pass, m] : measured) {
    INFO(pass);
    REQUIRE(m.median_ms.size() == 2);
    CHECK(m.median_ms[0] > 0);
    CHECK(m.median_ms[1] > 0);
    CHECK(m.median_ms[static_cast<std::size_t>(m.form)] <= m.median_ms[static_cast<std::size_t>(1 - m.form)]);
  }
  fs::path file;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename().string().rfind("pass-forms-", 0) == 0) file = entry.path();
  REQUIRE_FALSE(file.empty());
  const std::string text = readAll(file);
  CHECK(text.find("frontend i420 96x64 undistorted rgba") != std::string::npos);
  CHECK(text.find(ctx.deviceInfo().driver) != std::string::npos);

  // A stored choice is used as it is, however unlike a measurement it looks: here
  // every pass is told to use the layout it measured slower in.
  std::map<std::string, gpu::MeasuredForm> flipped = measured;
  for (auto& [pass, m] : flipped) m.form = 1 - m.form;
  ctx.passForms().store("frontend i420 96x64 undistorted rgba", flipped);
  {
    image::Frontend fe(ctx, cfg);
    for (const auto& [pass, m] : fe.passForms()) {
      INFO(pass);
      CHECK(m.form == flipped.at(pass).form);
      CHECK(m.median_ms == flipped.at(pass).median_ms);
    }
  }
  // Remeasure replaces it.
  image::FrontendConfig again = cfg;
  again.pass_forms = gpu::FormPolicy::Remeasure;
  image::Frontend fe(ctx, again);
  for (const auto& [pass, m] : fe.passForms()) {
    INFO(pass);
    CHECK(m.median_ms != flipped.at(pass).median_ms);
  }
  CHECK(ctx.validationErrors() == 0);
}
