#include "tests/fuzz/fuzz_parsers.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>

#include "bench/suite.h"
#include "bench/walk_scenario.h"
#include "engine/core/error.h"
#include "engine/geometry/camera.h"
#include "engine/geometry/pose_io.h"
#include "engine/perception/colour_classes.h"
#include "engine/render/model_loaders.h"
#include "engine/render/scene.h"
#include "engine/track/tracker_config.h"
#include "robots/robot_model.h"

namespace sensable::fuzz {
namespace {

using Bytes = std::span<const std::uint8_t>;

// One path per process and extension, overwritten by every input, so that no files
// pile up under TMPDIR.
std::string writeInput(Bytes bytes, const std::string& extension) {
  const char* dir = std::getenv("TMPDIR");
  const std::string path = std::string(dir && *dir ? dir : "/tmp") + "/sensable-fuzz-" + std::to_string(::getpid()) + extension;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  return path;
}

std::string text(Bytes bytes) { return {reinterpret_cast<const char*>(bytes.data()), bytes.size()}; }

bool startsWith(Bytes bytes, std::string_view prefix) {
  return bytes.size() >= prefix.size() && std::memcmp(bytes.data(), prefix.data(), prefix.size()) == 0;
}

// A user's camera file is named for its content (.xml or .yaml), so the first
// non-blank character picks the name; the loader itself goes by content.
std::string cameraExtension(Bytes bytes) {
  const auto first = std::find_if(bytes.begin(), bytes.end(), [](std::uint8_t c) { return c != ' ' && c != '\t' && c != '\r' && c != '\n'; });
  return first != bytes.end() && *first == '<' ? ".xml" : ".yaml";
}

struct Target {
  std::string name;
  std::function<void(Bytes)> parse;
};

const std::vector<Target>& targets() {
  static const std::vector<Target> all{
      {"cao", [](Bytes b) { render::loadCao(writeInput(b, ".cao")); }},
      {"wrl", [](Bytes b) { render::loadWrl(writeInput(b, ".wrl")); }},
      {"gltf", [](Bytes b) { render::loadGltf(writeInput(b, startsWith(b, "glTF") ? ".glb" : ".gltf")); }},
      {"camera", [](Bytes b) { geometry::loadCamera(writeInput(b, cameraExtension(b)), 640, 480); }},
      {"pose", [](Bytes b) { geometry::loadPose(writeInput(b, ".pos")); }},
      {"suite", [](Bytes b) { bench::loadSuite(writeInput(b, ".yaml")); }},
      {"walk_scenario", [](Bytes b) { bench::loadWalkScenario(writeInput(b, ".yaml")); }},
      {"robot", [](Bytes b) { robots::loadRobot(writeInput(b, ".yaml")); }},
      {"colour_classes", [](Bytes b) { perception::loadColourClasses(writeInput(b, ".yaml")); }},
      // Models a scene names are looked for in the project's scenes folder.
      {"scene", [](Bytes b) { render::parseScene(text(b), "fuzz.json", SENSABLE_SCENES_DIR); }},
      {"tracker_config", [](Bytes b) { track::parseTrackerConfig(text(b), "fuzz.yaml"); }},
  };
  return all;
}

}  // namespace

Outcome parseAs(std::string_view target, Bytes bytes, std::string* detail) {
  const auto& all = targets();
  const auto it = std::find_if(all.begin(), all.end(), [&](const Target& t) { return t.name == target; });
  if (it == all.end()) throw InputError("fuzz", "target", "'" + std::string(target) + "' is not a parser under fuzzing");
  try {
    it->parse(bytes);
    return Outcome::Parsed;
  } catch (const InputError& e) {
    if (detail) *detail = e.what();
    return Outcome::Refused;
  }
}

const std::vector<std::string>& targetNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Target& t : targets()) n.push_back(t.name);
    return n;
  }();
  return names;
}

}  // namespace sensable::fuzz
