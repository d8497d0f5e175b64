// Every subcommand refuses bad option values the same way: exit status 2 and one line
// "sensable: error: OPTION: VALUE: what was expected", never an abort.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "support/files.h"

namespace {

struct Outcome {
  int status = -1;
  std::string output;
};

// Runs the sensable tool with `args` (shell words), stdout and stderr together.
Outcome runSensable(const std::string& args) {
  const std::string command = std::string(SENSABLE_CLI) + " " + args + " 2>&1";
  Outcome o;
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe);
  std::array<char, 4096> buffer{};
  for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) o.output.append(buffer.data(), n);
  const int raw = pclose(pipe);
  o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  return o;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

struct BadValue {
  std::string args;
  const char* line;  // the whole error line expected
};

}  // namespace

TEST_CASE("every subcommand refuses a bad option value with exit status 2 and one line", "[cli]") {
  const std::string file = sensable::test::writeFile("cli_any_file.txt", "x");
  const std::string scenario = std::string(SENSABLE_SCENES_DIR) + "/walk/asimo_room.yaml";
  const std::string cupboard = std::string(SENSABLE_SCENES_DIR) + "/cupboard.json";
  const std::string model = " --model m.cao --init-pose p.pos --camera c.xml --images 'f%04d.pgm'";
  const std::vector<BadValue> table = {
      {"bench frontend --sizes abc", "sensable: error: --sizes: abc: expected WIDTHxHEIGHT, e.g. 1024x768"},
      {"bench frontend --sizes 640x480,0x2", "sensable: error: --sizes: 0x2: expected WIDTHxHEIGHT, e.g. 1024x768"},
      {"bench frontend --frames abc", "sensable: error: --frames: abc: expected a number of at least 1"},
      {"bench frontend --frames 2.5", "sensable: error: --frames: 2.5: expected an integer"},
      {"bench frontend --format yuv444", "sensable: error: --format: yuv444: expected i420, bgr8 or gray8"},
      {"bench frontend --sigma nan", "sensable: error: --sigma: nan: expected a number from 0.1 to 10"},
      {"bench overhead --open 99", "sensable: error: --open: 99: expected a number from 0 to 16"},
      {"bench render --width 0", "sensable: error: --width: 0: expected a number from 1 to 16384"},
      {"bench access --count 0", "sensable: error: --count: 0: expected a number from 1 to 67108864"},
      {"bench access --frames -3", "sensable: error: --frames: -3: expected a number of at least 1"},
      {"bench visibility --scenes cupboard.json", "sensable: error: --scenes: cupboard.json: expected SCENE.json:TARGET, e.g. cupboard.json:can"},
      {"bench visibility --batches 5000", "sensable: error: --batches: 5000: expected a number from 1 to 4096"},
      {"bench visibility --sizes 10", "sensable: error: --sizes: 10: expected WIDTHxHEIGHT, e.g. 1024x768"},
      {"bench perception-footsteps --runs 0", "sensable: error: --runs: 0: expected a number of at least 1"},
      {"bench track --frames 2", "sensable: error: --frames: 2: expected a number of at least 5"},
      {"bench track --sizes 64", "sensable: error: --sizes: 64: expected WIDTHxHEIGHT, e.g. 1024x768"},
      {"bench track --sweep 100,x", "sensable: error: --sweep: x: expected a number of at least 1"},
      {"bench init --runs many", "sensable: error: --runs: many: expected a number of at least 1"},
      {"bench footstep --lattice 1", "sensable: error: --lattice: 1: expected a number from 0.001 to 0.1"},
      {"bench footstep --budget inf", "sensable: error: --budget: inf: expected a positive number"},
      {"bench soak --frames abc", "sensable: error: --frames: abc: expected a number of at least 2"},
      {"bench soak --size 10", "sensable: error: --size: 10: expected a number from 64 to 4096"},
      {"bench run suite.yaml --jobs 0", "sensable: error: --jobs: 0: expected a number from 1 to 64"},
      {"bench run suite.yaml --baseline vsp", "sensable: error: --baseline: vsp: expected visp or none"},
      {"track --hypotheses 9" + std::string(model), "sensable: error: --hypotheses: 9: expected a number from 1 to 4"},
      {"track --fps 0" + std::string(model), "sensable: error: --fps: 0: expected a number from 0.1 to 1000"},
      {"track --size 64by48" + std::string(model), "sensable: error: --size: 64by48: expected WIDTHxHEIGHT, e.g. 1024x768"},
      {"track --yuv-format rgb565" + std::string(model),
       "sensable: error: --yuv-format: rgb565: expected uyvy, yuyv, uyyvyy, i420, nv12, gray8, rgb8 or bgr8"},
      {"init --model m.gltf --camera c.xml --image i.png --views 0", "sensable: error: --views: 0: expected a number from 1 to 4096"},
      {"init --model m.gltf --camera c.xml --image i.png --fill 2", "sensable: error: --fill: 2: expected a number from 0.01 to 1"},
      {"photo-texture --model m.cao --camera c.xml --image i.png --pose p.pos -o o.gltf --subdivisions 0",
       "sensable: error: --subdivisions: 0: expected a number from 1 to 64"},
      {"render-sequence s.json tripod -o out --fps 0", "sensable: error: --fps: 0: expected a number from 0.1 to 1000"},
      {"render-sequence s.json tripod -o out --format jpg", "sensable: error: --format: jpg: expected png, uyvy or uyyvyy"},
      {"calibrate-colours " + file + " --class a=1,1,2,2 --size 64by48", "sensable: error: --size: 64by48: expected WIDTHxHEIGHT, e.g. 1024x768"},
      {"calibrate-colours /nonexistent.uyvy --class a=1,1,2,2 --size 64x48",
       "sensable: error: frame: /nonexistent.uyvy: expected an existing file"},
      {"bench track --config /nonexistent.yaml", "sensable: error: --config: /nonexistent.yaml: expected an existing file"},
      {"sim walk " + scenario + " --planning-clock cpu", "sensable: error: --planning-clock: cpu: expected wall or simulated"},
      {"sim walk " + scenario + " --budget 0", "sensable: error: --budget: 0: expected a positive number"},
      {"sim walk " + scenario + " --runs 0", "sensable: error: --runs: 0: expected a number of at least 1"},
      {"sim walk " + scenario + " --velocities maybe", "sensable: error: --velocities: maybe: expected true or false"},
      {"visibility-map " + cupboard + " --target can -o m.png --camera-height -1",
       "sensable: error: --camera-height: -1: expected a positive number"},
      {"visibility-map " + cupboard + " --target can -o m.png --cell 0", "sensable: error: --cell: 0: expected a number from 0.005 to 10"},
      {"visibility-map /nonexistent.json --target can -o m.png", "sensable: error: scene: /nonexistent.json: expected an existing file"},
  };
  for (const BadValue& row : table) {
    INFO("sensable " << row.args);
    const Outcome o = runSensable(row.args);
    INFO(o.output);
    CHECK(o.status == 2);
    CHECK(o.output.find("terminate") == std::string::npos);
    const std::vector<std::string> said = lines(o.output);
    REQUIRE_FALSE(said.empty());
    CHECK(said.front() == row.line);
    int errors = 0;
    for (const std::string& l : said) errors += l.find("error") != std::string::npos;
    CHECK(errors == 1);
  }
}

TEST_CASE("--help succeeds and an unknown option is a usage error", "[cli]") {
  CHECK(runSensable("bench frontend --help").status == 0);
  const Outcome unknown = runSensable("devices --bogus");
  CHECK(unknown.status == 2);
  CHECK(lines(unknown.output).front() == "sensable: error: The following argument was not expected: --bogus");
}
