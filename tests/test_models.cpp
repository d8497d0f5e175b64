// Model loaders: the bundled ViSP models, every .cao feature, generated glTF files,
// and malformed or corrupted input, which must be refused with a located message.
#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstring>
#include <random>

#include "engine/core/error.h"
#include "engine/render/model_loaders.h"
#include "tests/support/files.h"

using namespace sensable;
using Catch::Contains;

namespace {

void checkBounds(const render::Model& m, Eigen::Vector3f min, Eigen::Vector3f max) {
  const render::Bounds b = m.bounds();
  REQUIRE_FALSE(b.empty);
  INFO("bounds " << b.min.transpose() << " .. " << b.max.transpose());
  CHECK((b.min - min).cwiseAbs().maxCoeff() < 1e-5f);
  CHECK((b.max - max).cwiseAbs().maxCoeff() < 1e-5f);
}

// A unit cube from 0 to 1 as glTF: 24 vertices (flat normals), UVs, a 2x2 texture,
// under a parent node translated by (1, 2, 3) with a child rotated about z.
std::string cubeGltfJson(const std::string& buffer_uri, std::size_t buffer_bytes, const std::string& image_uri) {
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
  "nodes":[{"name":"base","translation":[1,2,3],"children":[1]},
           {"name":"lid","mesh":0,"rotation":[0,0,0.7071068,0.7071068]}],
  "meshes":[{"name":"cube","primitives":[{"attributes":{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2},"indices":3,"material":0}]}],
  "materials":[{"name":"painted","pbrMetallicRoughness":{"baseColorFactor":[1,0.5,0.25,1],"baseColorTexture":{"index":0}}}],
  "textures":[{"source":0}],"images":[{"uri":")" + image_uri + R"("}],
  "buffers":[{"byteLength":)" + std::to_string(buffer_bytes) + R"(,"uri":")" + buffer_uri + R"("}],
  "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":288},{"buffer":0,"byteOffset":288,"byteLength":288},
                 {"buffer":0,"byteOffset":576,"byteLength":192},{"buffer":0,"byteOffset":768,"byteLength":72}],
  "accessors":[{"bufferView":0,"componentType":5126,"count":24,"type":"VEC3","min":[0,0,0],"max":[1,1,1]},
               {"bufferView":1,"componentType":5126,"count":24,"type":"VEC3"},
               {"bufferView":2,"componentType":5126,"count":24,"type":"VEC2"},
               {"bufferView":3,"componentType":5123,"count":36,"type":"SCALAR"}]})";
}

std::vector<std::uint8_t> cubeBuffer() {
  std::vector<float> pos, nrm, uv;
  std::vector<std::uint16_t> idx;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const auto base = static_cast<std::uint16_t>(pos.size() / 3);
      for (int corner = 0; corner < 4; ++corner) {
        float p[3];
        p[axis] = float(side);
        const int a = (axis + 1) % 3, b = (axis + 2) % 3;
        const int u = corner == 1 || corner == 2, v = corner >= 2;
        p[a] = float(side ? u : v);  // counter-clockwise from outside on both sides
        p[b] = float(side ? v : u);
        pos.insert(pos.end(), p, p + 3);
        float n[3] = {0, 0, 0};
        n[axis] = side ? 1.f : -1.f;
        nrm.insert(nrm.end(), n, n + 3);
        uv.insert(uv.end(), {float(u), float(v)});
      }
      idx.insert(idx.end(), {base, std::uint16_t(base + 1), std::uint16_t(base + 2), base, std::uint16_t(base + 2),
                             std::uint16_t(base + 3)});
    }
  std::vector<std::uint8_t> bytes(840);
  std::memcpy(bytes.data(), pos.data(), 288);
  std::memcpy(bytes.data() + 288, nrm.data(), 288);
  std::memcpy(bytes.data() + 576, uv.data(), 192);
  std::memcpy(bytes.data() + 768, idx.data(), 72);
  return bytes;
}

std::vector<std::uint8_t> texturePng() {
  cv::Mat bgr(2, 2, CV_8UC3, cv::Scalar(0, 0, 255));  // red
  bgr.at<cv::Vec3b>(1, 1) = cv::Vec3b(255, 0, 0);     // one blue texel
  std::vector<std::uint8_t> png;
  cv::imencode(".png", bgr, png);
  return png;
}

std::string embeddedCubeGltf() {
  const auto buffer = cubeBuffer();
  return cubeGltfJson("data:application/octet-stream;base64," + test::base64(buffer), buffer.size(),
                      "data:image/png;base64," + test::base64(texturePng()));
}

void appendLe32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s += char((v >> (8 * i)) & 0xFF);
}

// The same cube as a binary .glb: JSON chunk, then the BIN chunk with the geometry.
std::string cubeGlb() {
  const auto buffer = cubeBuffer();
  std::string json = cubeGltfJson("", buffer.size(), "data:image/png;base64," + test::base64(texturePng()));
  const std::string no_uri = R"(,"uri":"")";
  json.erase(json.find(no_uri), no_uri.size());
  while (json.size() % 4) json += ' ';
  std::string bin(buffer.begin(), buffer.end());
  while (bin.size() % 4) bin += '\0';
  std::string glb = "glTF";
  appendLe32(glb, 2);
  appendLe32(glb, std::uint32_t(12 + 8 + json.size() + 8 + bin.size()));
  appendLe32(glb, std::uint32_t(json.size()));
  glb += "JSON" + json;
  appendLe32(glb, std::uint32_t(bin.size()));
  glb += std::string("BIN\0", 4) + bin;
  return glb;
}

// Loading either succeeds or throws a sensable::Error; any other outcome fails.
void expectLoadsOrRefuses(const std::string& path) {
  try {
    (void)render::loadModel(path);
  } catch (const Error&) {
  } catch (const std::exception& e) {
    FAIL("not a sensable::Error: " << e.what());
  }
}

}  // namespace

TEST_CASE("the ViSP cube loads from .cao and .wrl alike", "[models]") {
  for (const char* name : {"cube.cao", "cube.wrl"}) {
    INFO(name);
    const render::Model m = render::loadModel(test::vispModel(name));
    CHECK(m.triangleCount() == 12);  // six quads
    CHECK(m.vertexCount() == 24);    // flat faces keep their own corners
    checkBounds(m, {-0.084f, 0, 0}, {0, 0.084f, 0.084f});
  }
}

TEST_CASE("a .cao cylinder becomes a smooth tessellated side", "[models]") {
  render::LoadOptions options;
  options.curve_segments = 24;
  const render::Model m = render::loadModel(test::vispModel("cube_and_cylinder.cao"), options);
  const int cylinder = m.findNode("cylinder0");
  REQUIRE(cylinder >= 0);
  const render::Mesh& side = m.meshes[std::size_t(m.nodes[std::size_t(cylinder)].meshes.at(0))];
  CHECK(side.smooth);
  CHECK(side.triangleCount() == 48);
  CHECK(m.triangleCount() == 12 + 48);
  checkBounds(m, {-0.21f, -0.07f, 0}, {0, 0.084f, 0.25f});
  const render::Model wrl = render::loadModel(test::vispModel("cube_and_cylinder.wrl"));
  CHECK(wrl.findNode("cyl_cylinder") >= 0);
  checkBounds(wrl, {-0.21f, -0.07f, 0}, {0, 0.084f, 0.25f});
}

TEST_CASE(".cao lines, faces of lines, named parts, circles and includes", "[models]") {
  test::writeFile("square.cao", R"(V1
# a unit square in z = 0 from its four lines
4
0 0 0
1 0 0
1 1 0
0 1 0
4
0 1 name="bottom edge" useLod=true minLineLengthThreshold=50
1 2
3 2
3 0
1
4 0 1 2 3 name=lid
0
0
0
)");
  const std::string path = test::writeFile("assembly.cao", R"(V1
load("square.cao")   # relative to this file
3
0 0 1
1 0 1
0 1 1
0
0
0
0
1
0.25 0 1 2 name=porthole
)");
  const render::Model m = render::loadModel(path);
  REQUIRE(m.findNode("square") >= 0);
  CHECK(m.nodes[std::size_t(m.findNode("square"))].parent == m.findNode("assembly"));
  REQUIRE(m.segments.size() == 4);
  CHECK(m.segments[0].name == "bottom edge");
  CHECK(m.segments[0].attributes.at("useLod") == "true");
  CHECK(m.segments[0].attributes.at("minLineLengthThreshold") == "50");
  const int lid = m.findNode("lid");
  REQUIRE(lid >= 0);
  CHECK(m.meshes[std::size_t(m.nodes[std::size_t(lid)].meshes.at(0))].triangleCount() == 2);
  const int porthole = m.findNode("porthole");
  REQUIRE(porthole >= 0);
  CHECK(m.meshes[std::size_t(m.nodes[std::size_t(porthole)].meshes.at(0))].triangleCount() == 30);  // 32-gon fan
  checkBounds(m, {-0.25f, -0.25f, 0}, {1, 1, 1});
}

TEST_CASE("glTF meshes, materials, textures and node transforms load from .gltf and .glb", "[models]") {
  for (const auto& [name, bytes] : {std::pair{std::string("cube.gltf"), embeddedCubeGltf()}, std::pair{std::string("cube.glb"), cubeGlb()}}) {
    INFO(name);
    const render::Model m = render::loadModel(test::writeFile(name, bytes));
    CHECK(m.vertexCount() == 24);
    CHECK(m.triangleCount() == 12);
    REQUIRE(m.nodes.size() == 2);
    CHECK(m.nodes[1].name == "lid");
    CHECK(m.nodes[1].parent == 0);
    // Rotated 90 degrees about z, then moved by (1, 2, 3): x in [0, 1] -> [0, 1] - y.
    checkBounds(m, {0, 2, 3}, {1, 3, 4});
    // The triangle corners come placed by their node, and span the same box.
    const std::vector<Eigen::Vector3f> corners = m.trianglePositions();
    REQUIRE(corners.size() == 3 * m.triangleCount());
    render::Bounds placed;
    for (const auto& p : corners) placed.add(p);
    CHECK(placed.min.isApprox(m.bounds().min, 1e-5f));
    CHECK(placed.max.isApprox(m.bounds().max, 1e-5f));
    for (std::size_t k = 0; k < corners.size(); k += 3)
      CHECK((corners[k + 1] - corners[k]).cross(corners[k + 2] - corners[k]).norm() > 0.5f);  // half of a unit face
    REQUIRE(m.materials.size() == 1);
    CHECK(m.materials[0].base_color.isApprox(Eigen::Vector4f(1, 0.5f, 0.25f, 1)));
    REQUIRE(m.textures.size() == 1);
    const render::Texture& t = m.textures[0];
    REQUIRE(t.width == 2);
    CHECK(t.rgba[0] == 255);             // red texel, RGBA order
    CHECK(t.rgba[3 * 4 + 2] == 255);     // the blue one
    CHECK(m.meshes[0].uvs.size() == 24);
    CHECK(m.meshes[0].normals.size() == 24);
  }
}

TEST_CASE("glTF buffers and images may be external files beside the model", "[models]") {
  const auto buffer = cubeBuffer();
  test::writeFile("external_cube.bin", std::string(buffer.begin(), buffer.end()));
  const auto png = texturePng();
  test::writeFile("external_texture.png", std::string(png.begin(), png.end()));
  const render::Model m =
      render::loadModel(test::writeFile("external_cube.gltf", cubeGltfJson("external_cube.bin", buffer.size(), "external_texture.png")));
  CHECK(m.triangleCount() == 12);
  REQUIRE(m.textures.size() == 1);
  CHECK(m.textures[0].width == 2);
  std::remove((test::tempDir() + "/external_texture.png").c_str());
  CHECK_THROWS_AS(render::loadModel(test::tempDir() + "/external_cube.gltf"), ParseError);
}

TEST_CASE("malformed models are refused with the file, the line and the problem", "[models][inputs]") {
  const auto refused = [](const std::string& name, const std::string& text) {
    const std::string path = test::writeFile(name, text);
    try {
      (void)render::loadModel(path);
    } catch (const ParseError& e) {
      CHECK(e.file() == path);
      return std::string(e.what());
    }
    FAIL(name << " was accepted");
    return std::string();
  };
  CHECK_THAT(refused("v2.cao", "V2\n0\n0\n0\n0\n"), Contains("v2.cao:1:") && Contains("expected the version line 'V1'"));
  CHECK_THAT(refused("range.cao", "V1\n2\n0 0 0\n1 1 1\n1\n0 5\n"), Contains("range.cao:6:") && Contains("out of range"));
  CHECK_THAT(refused("short.cao", "V1\n3\n0 0 0\n1 1\n"), Contains("short.cao:4:") && Contains("file ends"));
  CHECK_THAT(refused("word.cao", "V1\n1\n0 zero 0\n"), Contains("word.cao:3:") && Contains("got 'zero'"));
  CHECK_THAT(refused("open.cao", "V1\n2\n0 0 0\n1 0 0\n2\n0 1\n1 0\n1\n2 0 0\n"), Contains("open.cao"));
  CHECK_THAT(refused("include.cao", "V1\nload(\"nowhere.cao\")\n0\n"), Contains("include.cao:2:") && Contains("nowhere.cao") && Contains("cannot be opened"));
  CHECK_THAT(refused("attr.cao", "V1\n2\n0 0 0\n1 0 0\n1\n0 1 junk\n"), Contains("attr.cao:6:") && Contains("key=value"));
  CHECK_THAT(refused("noheader.wrl", "Shape {}\n"), Contains("noheader.wrl:1:") && Contains("#VRML V2.0"));
  CHECK_THAT(refused("unclosed.wrl", "#VRML V2.0 utf8\nShape {\n geometry IndexedFaceSet {\n"), Contains("unclosed.wrl:3:") && Contains("not closed"));
  CHECK_THAT(refused("index.wrl", "#VRML V2.0 utf8\nShape { geometry IndexedFaceSet {\n coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] }\n coordIndex [ 0 1 7 -1 ] } }\n"),
             Contains("index.wrl:4:") && Contains("not a point index"));
  CHECK_THAT(refused("box.wrl", "#VRML V2.0 utf8\nShape {\n geometry Box { size 1 1 1 } }\n"), Contains("box.wrl:3:") && Contains("Box is not supported"));
  CHECK_THAT(refused("garbage.gltf", "{ this is not json"), Contains("garbage.gltf"));
  std::string bad_accessor = embeddedCubeGltf();
  bad_accessor.replace(bad_accessor.find("\"count\":36"), 10, "\"count\":99");
  CHECK_THAT(refused("accessor.gltf", bad_accessor), Contains("accessor.gltf") && Contains("runs past its buffer"));
  CHECK_THAT(refused("model.obj", "v 0 0 0\n"), Contains("unknown model format '.obj'"));
  CHECK_THROWS_WITH(render::loadModel("/nonexistent/model.cao"), Contains("/nonexistent/model.cao") && Contains("does not exist"));
}

TEST_CASE("truncated and corrupted model files are refused, never crash", "[models][inputs]") {
  std::mt19937 rng(11);
  const std::vector<std::pair<std::string, std::string>> originals = {
      {"fuzz.cao", test::readFile(test::vispModel("cube_and_cylinder.cao"))},
      {"fuzz.wrl", test::readFile(test::vispModel("cube_and_cylinder.wrl"))},
      {"fuzz.gltf", embeddedCubeGltf()},
      {"fuzz.glb", cubeGlb()}};
  for (const auto& [name, original] : originals) {
    INFO(name);
    for (int cut = 0; cut < 40; ++cut) expectLoadsOrRefuses(test::writeFile(name, original.substr(0, original.size() * std::size_t(cut) / 40)));
    std::uniform_int_distribution<std::size_t> where(0, original.size() - 1);
    std::uniform_int_distribution<int> byte(0, 255);
    for (int trial = 0; trial < 150; ++trial) {
      std::string mutated = original;
      for (int k = 0; k < 1 + trial % 4; ++k) mutated[where(rng)] = char(byte(rng));
      expectLoadsOrRefuses(test::writeFile(name, mutated));
    }
  }
}
