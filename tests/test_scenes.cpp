// Scene files: every bundled scene loads; shapes, parts, materials and procedural
// textures; bad scenes are refused naming the field.
#include <catch2/catch.hpp>

#include <filesystem>

#include "engine/core/error.h"
#include "engine/render/edge_model.h"
#include "engine/render/procedural.h"
#include "engine/render/scene.h"

using namespace sensable;
using Catch::Contains;

namespace {
std::string scenePath(const std::string& name) { return std::string(SENSABLE_SCENES_DIR) + "/" + name; }
}  // namespace

TEST_CASE("every bundled scene loads", "[scenes]") {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(SENSABLE_SCENES_DIR)) {
    if (entry.path().extension() != ".json") continue;
    INFO(entry.path());
    const render::Scene scene = render::loadScene(entry.path().string());
    CHECK_FALSE(scene.objects.empty());
    CHECK(std::any_of(scene.objects.begin(), scene.objects.end(), [](const auto& o) { return o.tracked; }));
    ++count;
  }
  CHECK(count >= 6);
}

TEST_CASE("the stairs are one closed solid with the edges of their profile", "[scenes][edges]") {
  const render::Scene scene = render::loadScene(scenePath("stairs_brick.json"));
  const int stairs = scene.findObject("stairs");
  REQUIRE(stairs >= 0);
  const render::Model& model = scene.models[std::size_t(scene.objects[std::size_t(stairs)].model)];
  const render::EdgeModel edges = render::EdgeModel::build(model);
  // Eight profile corners: eight edges across the width, eight along each side.
  CHECK(edges.edges().size() == 24);
  for (const auto& e : edges.edges()) CHECK(e.kind == render::EdgeKind::Crease);
  const render::Bounds b = model.bounds();
  CHECK(b.max.z() == Approx(0.45f));
  CHECK(b.max.x() == Approx(0.9f));
  REQUIRE(model.textures.size() == 1);
  CHECK(model.meshes[0].uvs.size() == model.meshes[0].positions.size());
}

TEST_CASE("composite objects keep their parts as nodes", "[scenes]") {
  const render::Scene scene = render::loadScene(scenePath("door.json"));
  const render::Model& frame = scene.models[std::size_t(scene.objects[std::size_t(scene.findObject("frame"))].model)];
  CHECK(frame.findNode("lintel") >= 0);
  CHECK(frame.bounds().max.z() == Approx(2.2f));
  CHECK(scene.objects[std::size_t(scene.findObject("floor"))].tracked == false);
  const render::Bounds world = scene.bounds();
  CHECK(world.max.z() == Approx(2.2f));
}

TEST_CASE("procedural textures tile and differ by type", "[scenes]") {
  render::TextureSpec checker;
  checker.type = "checker";
  checker.size = 16;
  checker.cells = 2;
  const auto t = render::proceduralTexture(checker);
  CHECK(t.rgba[0] != t.rgba[8 * 4]);  // neighbouring cells differ
  render::TextureSpec noise;
  noise.type = "noise";
  noise.size = 64;
  const auto n = render::proceduralTexture(noise);
  // Tiling: the first and last columns are neighbours when the texture repeats.
  int jump = 0;
  for (int y = 0; y < 64; ++y) jump = std::max(jump, std::abs(int(n.rgba[std::size_t(y * 64) * 4]) - int(n.rgba[std::size_t(y * 64 + 63) * 4])));
  CHECK(jump < 40);
  render::TextureSpec bad;
  bad.type = "marble";
  CHECK_THROWS_WITH(render::proceduralTexture(bad, "s.json"), Contains("s.json") && Contains("unknown texture 'marble'"));
}

TEST_CASE("bad scenes are refused naming the field", "[scenes][inputs]") {
  const auto refused = [](const std::string& text) {
    try {
      (void)render::parseScene(text, "scene.json", ".");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    FAIL("accepted: " << text);
    return std::string();
  };
  CHECK_THAT(refused("{ \"objects\": [ "), Contains("scene.json") && Contains("not valid JSON"));
  CHECK_THAT(refused("{}"), Contains("objects") && Contains("non-empty array"));
  CHECK_THAT(refused(R"({"objects":[{"shape":{"type":"sphere"}}]})"), Contains("objects[0].shape.type") && Contains("unknown shape 'sphere'"));
  CHECK_THAT(refused(R"({"objects":[{"shape":{"type":"box"}}]})"), Contains("objects[0].shape.size") && Contains("missing"));
  CHECK_THAT(refused(R"({"objects":[{"shape":{"type":"box","size":[1,-1,1]}}]})"), Contains("objects[0].shape") && Contains("positive"));
  CHECK_THAT(refused(R"({"objects":[{"name":"a","shape":{"type":"box","size":[1,1,1]}},{"name":"a","shape":{"type":"box","size":[1,1,1]}}]})"),
             Contains("objects[1].name") && Contains("used twice"));
  CHECK_THAT(refused(R"({"objects":[{"model":"x.cao","shape":{"type":"box","size":[1,1,1]}}]})"), Contains("exactly one of"));
  CHECK_THAT(refused(R"({"objects":[{"model":"missing.cao"}]})"), Contains("missing.cao") && Contains("does not exist"));
  CHECK_THAT(refused(R"({"objects":[{"shape":{"type":"box","size":[1,1,1]},"pose":{"translation":[0,"x",0]}}]})"),
             Contains("objects[0].pose.translation"));
  CHECK_THAT(refused(R"({"objects":[{"shape":{"type":"box","size":[1,1,1]},"material":{"texture":{"type":"fur"}}}]})"),
             Contains("objects[0].material.texture") && Contains("unknown texture 'fur'"));
}
