// Benchmark suites: paths relative to the suite file, every key checked, one clear
// message per mistake.
#include <catch2/catch.hpp>

#include <filesystem>

#include "bench/suite.h"
#include "engine/core/error.h"
#include "tests/support/files.h"

using namespace sensable;

namespace {

// A suite directory with the files a sequence names (loadSuite checks only that they
// exist), and the suite itself.
std::string writeSuite(const std::string& dir, const std::string& yaml) {
  const std::string root = test::tempDir() + "/" + dir;
  std::filesystem::create_directories(root + "/cube");
  for (const char* name : {"cube/frame0000.pgm", "cube/frame0005.pgm", "cube.xml", "cube.cao", "cube.0.pos", "lid.cao", "lid.pos",
                           "cube_gt.txt", "times.txt"})
    test::writeFile(dir + "/" + name, "x");
  return test::writeFile(dir + "/suite.yaml", yaml);
}

const char* const kGood = R"(suite: smoke
sequences:
  - name: cube
    images: cube/frame%04d.pgm
    camera: cube.xml
    models: cube.cao
    init: cube.0.pos
    ground_truth: {format: tum, path: cube_gt.txt, time_tolerance: 0.01}
    config: {tracker: {roi_margin: 8}}
  - name: two
    images: cube/frame%04d.pgm
    first: 5
    camera: cube.xml
    models: [cube.cao, lid.cao]
    init: [cube.0.pos, lid.pos]
    timestamps: times.txt
    ground_truth:
      - {format: poses, path: cube_gt.txt}
      - {format: matrices, path: gt/%04d.txt, first: 3}
)";

}  // namespace

TEST_CASE("a suite's sequences load with paths relative to the suite file", "[bench][inputs]") {
  const std::string path = writeSuite("suite_good", kGood);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const bench::Suite suite = bench::loadSuite(path);
  CHECK(suite.name == "smoke");
  REQUIRE(suite.sequences.size() == 2);
  const bench::SuiteSequence& cube = suite.sequences[0];
  CHECK(cube.name == "cube");
  CHECK(cube.frames.kind == bench::SuiteFrames::Kind::Images);
  CHECK(cube.frames.path == dir + "/cube/frame%04d.pgm");
  CHECK(cube.camera == dir + "/cube.xml");
  REQUIRE(cube.models.size() == 1);
  CHECK(cube.init[0] == dir + "/cube.0.pos");
  CHECK(cube.fps == 30);
  REQUIRE(cube.ground_truth.size() == 1);
  CHECK(cube.ground_truth[0].format == eval::PoseFormat::Tum);
  CHECK(cube.ground_truth[0].time_tolerance == 0.01);
  CHECK(cube.config.find("roi_margin") != std::string::npos);
  const bench::SuiteSequence& two = suite.sequences[1];
  CHECK(two.frames.first == 5);
  CHECK(two.models.size() == 2);
  CHECK(two.timestamps == dir + "/times.txt");
  REQUIRE(two.ground_truth.size() == 2);
  CHECK(two.ground_truth[1].format == eval::PoseFormat::Matrices);
  CHECK(two.ground_truth[1].path == dir + "/gt/%04d.txt");  // a pattern: its files need not all exist
  CHECK(two.ground_truth[1].first_index == 3);
}

TEST_CASE("a synthetic sequence names its scene and renderer options, and nothing it makes itself", "[bench][inputs]") {
  const std::string scene = std::string(SENSABLE_SCENES_DIR) + "/stairs_white.json";
  const std::string path = writeSuite("suite_synthetic", "sequences:\n  - name: stairs\n    synthetic: {scene: " + scene +
                                                             ", trajectory: walking, width: 320, height: 240, duration: 2, noise: 3}\n");
  const bench::Suite suite = bench::loadSuite(path);
  REQUIRE(suite.sequences[0].synthetic);
  const bench::SuiteSynthetic& y = *suite.sequences[0].synthetic;
  CHECK(y.scene == scene);
  CHECK(y.trajectory == "walking");
  CHECK(y.width == 320);
  CHECK(y.duration == 2);
  CHECK(y.noise == 3);
  CHECK(suite.name == "suite");  // no suite: key, the file's stem
  CHECK_THROWS_WITH(bench::loadSuite(writeSuite("suite_synthetic_mixed", "sequences:\n  - name: stairs\n    camera: cube.xml\n"
                                                                         "    synthetic: {scene: " + scene + ", trajectory: walking}\n")),
                    Catch::Contains("sequences[0]: camera: does not go with synthetic"));
  CHECK_THROWS_WITH(bench::loadSuite(writeSuite("suite_synthetic_key", "sequences:\n  - name: stairs\n"
                                                                       "    synthetic: {scene: " + scene + ", trajectory: walking, blur: 1}\n")),
                    Catch::Contains("sequences[0].synthetic: blur: is not a suite key"));
}

TEST_CASE("a sequence may find its objects itself: init: auto with auto_init's options", "[bench][inputs]") {
  std::string yaml = kGood;
  yaml.replace(yaml.find("init: cube.0.pos"), 16,
               "init: auto\n    auto_init: {models: cube.cao, views: 16, min_elevation: -80, fill: 0.3, ratio: 0.8, lost_frames: 3}");
  yaml.replace(yaml.find("init: [cube.0.pos, lid.pos]"), 27, "init: [auto, lid.pos]\n    auto_init: {models: ['-', lid.cao], reacquire: true}");
  const std::string path = writeSuite("suite_auto", yaml);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const bench::Suite suite = bench::loadSuite(path);
  const bench::SuiteSequence& cube = suite.sequences[0];
  CHECK(cube.init == std::vector<std::string>{"auto"});
  CHECK(cube.auto_init.models == std::vector<std::string>{dir + "/cube.cao"});
  CHECK(cube.auto_init.views.views == 16);
  CHECK(cube.auto_init.views.min_elevation_deg == -80);
  CHECK(cube.auto_init.views.max_elevation_deg == 60);  // the default
  CHECK(cube.auto_init.views.fill == 0.3);
  CHECK(cube.auto_init.ratio == 0.8);
  CHECK(cube.auto_init.lost_frames == 3);
  CHECK_FALSE(cube.auto_init.reacquire);
  const bench::SuiteSequence& two = suite.sequences[1];
  CHECK(two.init == std::vector<std::string>{"auto", dir + "/lid.pos"});
  CHECK(two.auto_init.models == std::vector<std::string>{"-", dir + "/lid.cao"});
  CHECK(two.auto_init.reacquire);

  const std::string scene = std::string(SENSABLE_SCENES_DIR) + "/stairs_brick.json";
  const std::string synthetic = "sequences:\n  - name: stairs\n    synthetic: {scene: " + scene + ", trajectory: walking}\n";
  CHECK(bench::loadSuite(writeSuite("suite_auto_synthetic", synthetic + "    init: auto\n")).sequences[0].init ==
        std::vector<std::string>{"auto"});
  CHECK_THROWS_WITH(bench::loadSuite(writeSuite("suite_auto_synthetic_pose", synthetic + "    init: cube.0.pos\n")),
                    Catch::Contains("sequences[0]: init: a synthetic sequence starts at its true poses, or says auto"));
  CHECK_THROWS_WITH(bench::loadSuite(writeSuite("suite_auto_synthetic_models", synthetic + "    init: auto\n    auto_init: {models: cube.cao}\n")),
                    Catch::Contains("sequences[0].auto_init: models: a synthetic sequence's scene has textured models already"));
}

TEST_CASE("suite mistakes are refused naming the file, the sequence and the key", "[bench][inputs]") {
  const std::string good = kGood;
  const auto refused = [&](const std::string& dir, const std::string& from, const std::string& to) {
    std::string yaml = good;
    const auto at = yaml.find(from);
    REQUIRE(at != std::string::npos);
    yaml.replace(at, from.size(), to);
    const std::string path = writeSuite(dir, yaml);
    try {
      bench::loadSuite(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  CHECK_THAT(refused("suite_camera", "camera: cube.xml", "camera: nothere.xml"),
             Catch::Contains("suite.yaml: sequences[0]: camera: nothere.xml does not exist"));
  CHECK_THAT(refused("suite_key", "camera: cube.xml", "camra: cube.xml"), Catch::Contains("sequences[0]: camra: is not a suite key"));
  CHECK_THAT(refused("suite_kinds", "    images: cube/frame%04d.pgm\n    camera", "    images: cube/frame%04d.pgm\n    video: cube.xml\n    camera"),
             Catch::Contains("sequences[0]: frames: give exactly one of images, video or raw"));
  CHECK_THAT(refused("suite_frame", "first: 5", "first: 7"), Catch::Contains("sequences[1]: images: no frame 7"));
  CHECK_THAT(refused("suite_init", "init: [cube.0.pos, lid.pos]", "init: [cube.0.pos]"),
             Catch::Contains("sequences[1]: init: 1 poses for 2 models"));
  CHECK_THAT(refused("suite_init_file", "init: [cube.0.pos, lid.pos]", "init: [auto, lid.0.pos]"),
             Catch::Contains("sequences[1]: init: lid.0.pos does not exist"));
  CHECK_THAT(refused("suite_auto_unused", "init: cube.0.pos", "init: cube.0.pos\n    auto_init: {views: 8}"),
             Catch::Contains("sequences[0]: auto_init: is used only with init: auto or reacquire: true"));
  CHECK_THAT(refused("suite_auto_key", "init: cube.0.pos", "init: auto\n    auto_init: {view: 8}"),
             Catch::Contains("sequences[0].auto_init: view: is not a suite key"));
  CHECK_THAT(refused("suite_auto_ratio", "init: cube.0.pos", "init: auto\n    auto_init: {ratio: 1.5}"),
             Catch::Contains("sequences[0].auto_init: ratio: must be in (0, 1)"));
  CHECK_THAT(refused("suite_auto_models", "init: [cube.0.pos, lid.pos]", "init: auto\n    auto_init: {models: [cube.cao]}"),
             Catch::Contains("sequences[1].auto_init: models: 1 for 2 models"));
  CHECK_THAT(refused("suite_config", "roi_margin: 8", "roi_margn: 8"),
             Catch::Contains("sequences[0].config: tracker.roi_margn: is not a tracker setting"));
  CHECK_THAT(refused("suite_gt", "format: tum", "format: csv"), Catch::Contains("sequences[0].ground_truth: format: 'csv' is not one of"));
  CHECK_THAT(refused("suite_gt_count", "      - {format: matrices, path: gt/%04d.txt, first: 3}\n", ""),
             Catch::Contains("sequences[1]: ground_truth: 1 references for 2 models"));
  CHECK_THAT(refused("suite_name", "name: two", "name: cube"), Catch::Contains("sequences[1]: name: 'cube' is used twice"));
  CHECK_THAT(refused("suite_fps", "timestamps: times.txt", "fps: fast"), Catch::Contains("sequences[1]: fps: has the wrong type"));
  CHECK_THAT(refused("suite_top", "suite: smoke", "suite: smoke\nrepeat: 2"), Catch::Contains("suite.yaml: repeat: is not a suite key"));
  CHECK_THROWS_WITH(bench::loadSuite(test::tempDir() + "/absent.yaml"), Catch::Contains("absent.yaml: suite: does not exist"));
  CHECK_THROWS_AS(bench::loadSuite(writeSuite("suite_syntax", "sequences: [unclosed\n")), ParseError);
  CHECK_THROWS_WITH(bench::loadSuite(writeSuite("suite_empty", "suite: nothing\nsequences: []\n")),
                    Catch::Contains("sequences: must be a non-empty list"));
}
