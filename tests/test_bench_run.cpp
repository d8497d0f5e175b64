// `sensable bench run` on the real ViSP cube: the report's fields, the summary, and an
// interrupted run that keeps the sequences it finished.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "bench/visp_baseline.h"
#include "engine/geometry/pose_io.h"
#include "tests/support/files.h"
#include "tests/support/gpu_test.h"
#include "tools/bench_run.h"

using namespace sensable;
using nlohmann::json;

namespace {

const std::string kMbt = "/usr/share/visp-images-data/ViSP-images/mbt/";

json readJson(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  return json::parse(in);
}

// The fields docs/bench_report.md promises, with their types.
void checkReport(const json& r) {
  CHECK(r.at("schema") == "sensable-bench-report/1");
  CHECK(r.at("suite").is_string());
  CHECK(r.at("started").is_string());
  CHECK(r.at("interrupted").is_boolean());
  CHECK(r.at("not_run").is_array());
  for (const char* key : {"host", "os", "device", "driver"}) CHECK(r.at("machine").at(key).is_string());
  CHECK(r.at("machine").at("cpus").is_number_integer());
  for (const json& s : r.at("sequences")) {
    CHECK(s.at("name").is_string());
    CHECK(s.at("frames").is_number_integer());
    CHECK(s.at("time_ms").at("median").is_number());
    REQUIRE(s.at("passes").is_array());
    for (const json& p : s.at("passes")) {
      CHECK(p.at("name").is_string());
      CHECK(p.at("gpu_ms_median").is_number());
    }
    for (const json& o : s.at("objects")) {
      CHECK(o.at("lost_frames").is_number_integer());
      CHECK(o.at("confidence").at("mean").is_number());
      const json& accuracy = o.at("accuracy");
      CHECK((accuracy.is_null() || accuracy.at("translation_mm").at("mean").is_number() ||
             accuracy.at("frames_without_pose") == accuracy.at("frames")));
    }
    CHECK(s.at("baseline").at("name").is_string());
    CHECK(s.at("baseline_klt").at("name").is_string());
    CHECK(s.at("per_frame").size() == s.at("frames").get<std::size_t>());
    CHECK(s.at("per_frame")[0].at("objects")[0].at("pose").size() == 7);
    CHECK(s.at("per_frame")[0].at("objects")[0].at("posed").is_boolean());
  }
}

}  // namespace

GPU_TEST_CASE("bench run reports every sequence, and an interrupted run keeps those it finished", "[bench][cli]") {
  REQUIRE(std::filesystem::exists(kMbt + "cube.cao"));  // tools/setup-debian.sh installs visp-images-data
  // "Ground truth" for the first sequence: the initial pose held for ten frames, in the
  // --poses-out format; the cube moves little in them.
  std::filesystem::create_directories(test::tempDir() + "/bench_run");
  const Eigen::Isometry3d start = geometry::loadPose(kMbt + "cube.0.pos");
  const Eigen::Quaterniond q(start.linear());
  std::string truth;
  for (int f = 0; f < 10; ++f)
    truth += std::to_string(f) + " " + std::to_string(start.translation().x()) + " " + std::to_string(start.translation().y()) + " " +
             std::to_string(start.translation().z()) + " " + std::to_string(q.x()) + " " + std::to_string(q.y()) + " " +
             std::to_string(q.z()) + " " + std::to_string(q.w()) + " 1\n";
  test::writeFile("bench_run/held.poses", truth);
  std::string sequence = "    images: " + kMbt + "cube/image%04d.pgm\n    camera: " + kMbt + "cube.xml\n    models: " + kMbt +
                         "cube.cao\n    init: " + kMbt + "cube.0.pos\n";
  // A third, rendered into a private cache on first use: a third of a second of a
  // tripod camera before the stairs at 640x480 (a semicircle that short would sweep
  // the whole half circle in ten frames).
  setenv("SENSABLE_CACHE_DIR", (test::tempDir() + "/bench_run/cache").c_str(), 1);
  const std::string suite = test::writeFile("bench_run/suite.yaml", "suite: smoke\nsequences:\n  - name: first\n" + sequence +
                                                                        "    ground_truth: {format: poses, path: held.poses}\n"
                                                                        "  - name: second\n" + sequence +
                                                                        "  - name: stairs\n    synthetic: {scene: " +
                                                                        std::string(SENSABLE_SCENES_DIR) +
                                                                        "/stairs_white.json, trajectory: tripod, width: 640, "
                                                                        "height: 480, duration: 0.34}\n");
  tools::BenchRunOptions options;
  options.suite = suite;
  options.max_frames = 10;
  options.timed_every = 4;
  options.out_dir = test::tempDir() + "/bench_run/full";
  std::atomic<bool> stop{false};
  REQUIRE(tools::runBenchSuite(options, stop) == 0);
  const json report = readJson(options.out_dir + "/report.json");
  checkReport(report);
  CHECK(!report["interrupted"].get<bool>());
  CHECK(report["not_run"].empty());
  REQUIRE(report["sequences"].size() == 3);
  const json& first = report["sequences"][0];
  CHECK(first["frames"] == 10);
  CHECK(!first["passes"].empty());
  CHECK(first["objects"][0]["lost_frames"] == 0);
  REQUIRE(!first["objects"][0]["accuracy"].is_null());
  CHECK(first["objects"][0]["accuracy"]["frames"] == 10);
  CHECK(first["objects"][0]["accuracy"]["translation_mm"]["max"].get<double>() < 20);
  CHECK(first["objects"][0]["accuracy"]["success_5cm_5deg"] == 1.0);
  CHECK(first["objects"][0]["accuracy"]["auc_add"].get<double>() > 0.5);  // ADD well under a fifth of the cube's diameter
  CHECK(report["sequences"][1]["objects"][0]["accuracy"].is_null());  // no ground truth
  // The rendered stairs come with their ground truth, and ViSP gets a .cao of them.
  const json& stairs = report["sequences"][2];
  CHECK(stairs["frames"] == 10);
  CHECK(stairs["width"] == 640);
  REQUIRE(!stairs["objects"][0]["accuracy"].is_null());
  CHECK(stairs["objects"][0]["accuracy"]["frames"] == 10);
  CHECK(stairs["objects"][0]["accuracy"]["translation_mm"]["max"].get<double>() < 10);
  CHECK(stairs["objects"][0]["lost_frames"] == 0);
  std::size_t cached = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::tempDir() + "/bench_run/cache/sequences")) {
    ++cached;
    CHECK(std::filesystem::exists(entry.path() / "ground_truth.csv"));
  }
  CHECK(cached == 1);
  if (!bench::VispTracker::version().empty()) {
    CHECK(first["baseline"]["time_ms"]["median"].get<double>() > 0);
    // ViSP ran every frame, so the ratio is over all our timed frames.
    CHECK(first["baseline"]["ratio_frames"] == first["time_ms"]["frames"]);
    CHECK(first["baseline"]["agreement"]["translation_mm"]["median"].get<double>() < 20);  // both locked on the cube
    CHECK(first["baseline_klt"]["name"].get<std::string>().find("edge+KLT") != std::string::npos);
    CHECK(first["baseline_klt"]["time_ms"]["median"].get<double>() > 0);
    CHECK(first["baseline_klt"]["agreement"]["translation_mm"]["median"].get<double>() < 20);
  }
  for (const char* plot : {"over_time", "passes"}) {
    const std::string file = options.out_dir + "/" + first["plots"][plot].get<std::string>();
    std::ifstream png(file, std::ios::binary);
    char magic[8] = {};
    png.read(magic, 8);
    CHECK(std::string(magic + 1, 3) == "PNG");
  }
  std::ifstream summary(options.out_dir + "/summary.md");
  const std::string md((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  CHECK_THAT(md, Catch::Contains("| first | 10 |") && Catch::Contains("| second | 10 |"));

  // Stopped (as SIGINT does) four frames into the second sequence.
  options.out_dir = test::tempDir() + "/bench_run/interrupted";
  std::size_t reported_frames = 0;
  const auto stop_in_second = [&](const tools::Progress& p) {
    if (p.sequence == "first") reported_frames = p.frames;
    if (p.sequence == "second" && p.frame == 3) stop = true;
  };
  CHECK(tools::runBenchSuite(options, stop, stop_in_second) == 130);
  CHECK(reported_frames == 10);  // the cube's 218 images, capped by --frames
  const json partial = readJson(options.out_dir + "/report.json");
  checkReport(partial);
  CHECK(partial["interrupted"].get<bool>());
  REQUIRE(partial["sequences"].size() == 1);
  CHECK(partial["sequences"][0]["name"] == "first");
  CHECK(partial["not_run"] == json::array({"second", "stairs"}));
  CHECK(!std::filesystem::exists(options.out_dir + "/report.json.partial"));
  std::ifstream partial_summary(options.out_dir + "/summary.md");
  const std::string partial_md((std::istreambuf_iterator<char>(partial_summary)), std::istreambuf_iterator<char>());
  CHECK_THAT(partial_md, Catch::Contains("Interrupted; not run: second stairs"));
}

GPU_TEST_CASE("a synthetic sequence that says init: auto finds its object in the first frame and tracks from there",
              "[bench][cli]") {
  std::filesystem::create_directories(test::tempDir() + "/bench_run_auto");
  setenv("SENSABLE_CACHE_DIR", (test::tempDir() + "/bench_run_auto/cache").c_str(), 1);
  const std::string suite = test::writeFile(
      "bench_run_auto/suite.yaml", "sequences:\n  - name: box\n    synthetic: {scene: " + std::string(SENSABLE_SCENES_DIR) +
                                       "/cereal_box.json, trajectory: tripod, width: 640, height: 480, duration: 0.34, noise: 2}\n"
                                       "    init: auto\n"
                                       // Untextured: never found, so no frame has a pose to measure.
                                       "  - name: white\n    synthetic: {scene: " + std::string(SENSABLE_SCENES_DIR) +
                                       "/stairs_white.json, trajectory: tripod, width: 320, height: 240, duration: 0.34}\n"
                                       "    init: auto\n");
  tools::BenchRunOptions options;
  options.suite = suite;
  options.max_frames = 10;
  options.overlay = false;
  options.out_dir = test::tempDir() + "/bench_run_auto/out";
  std::atomic<bool> stop{false};
  REQUIRE(tools::runBenchSuite(options, stop) == 0);
  const json report = readJson(options.out_dir + "/report.json");
  checkReport(report);
  const json& box = report["sequences"][0];
  const json& events = box.at("acquisition_events");
  INFO(events.dump());
  REQUIRE(events.size() >= 2);
  CHECK(events[0]["event"] == "found");
  CHECK(events[0]["frame"] == 0);
  CHECK(events[0]["verified"].get<int>() >= 24);
  CHECK(events[1]["event"] == "resumed");
  CHECK(events[1]["frame"] == 1);
  const json& accuracy = box["objects"][0]["accuracy"];
  CHECK(accuracy["frames"] == 10);
  CHECK(accuracy["frames_without_pose"] == 0);  // the pose found in frame 0 is that frame's
  // The box faces the camera 2 m away, where its depth is the least observed: 30 mm is
  // 1.5 % of the distance, or a 0.8 px change in the box's 56 px width.
  CHECK(accuracy["translation_mm"]["max"].get<double>() < 30);
  CHECK(accuracy["rotation_deg"]["max"].get<double>() < 1);
  CHECK_THAT(box["baseline"]["skipped"].get<std::string>(), Catch::Contains("needs a starting pose"));

  const json& white = report["sequences"][1];
  CHECK(white["acquisition_events"].empty());
  const json& never = white["objects"][0]["accuracy"];
  CHECK(never["frames_without_pose"] == 10);
  CHECK(never["translation_mm"]["mean"].is_null());  // not the zero of no values
  CHECK(never["success_5cm_5deg"] == 0.0);
  CHECK(never["auc_add"] == 0.0);
  std::ifstream summary(options.out_dir + "/summary.md");
  const std::string text((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Catch::Contains("white initialises itself: no losses or finds"));
  CHECK_THAT(white["objects"][0]["last_init_failure"].get<std::string>(), Catch::Contains("the model has no texture"));
}
