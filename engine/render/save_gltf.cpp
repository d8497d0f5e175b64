#include "engine/render/save_gltf.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstring>

#include "engine/core/atomic_file.h"
#include "engine/core/base64.h"
#include "engine/core/error.h"

namespace sensable::render {
namespace {

using nlohmann::json;

// Appends `data` to the buffer (4-byte aligned) and returns its buffer view.
int addView(json& gltf, std::string& buffer, const void* data, std::size_t bytes, int target) {
  while (buffer.size() % 4) buffer.push_back('\0');
  json view = {{"buffer", 0}, {"byteOffset", buffer.size()}, {"byteLength", bytes}};
  if (target) view["target"] = target;
  buffer.append(static_cast<const char*>(data), bytes);
  gltf["bufferViews"].push_back(view);
  return int(gltf["bufferViews"].size()) - 1;
}

int addAccessor(json& gltf, int view, int component, std::size_t count, const char* type) {
  gltf["accessors"].push_back({{"bufferView", view}, {"componentType", component}, {"count", count}, {"type", type}});
  return int(gltf["accessors"].size()) - 1;
}

}  // namespace

void saveGltf(const Model& model, const std::string& path) {
  json gltf;
  gltf["asset"] = {{"version", "2.0"}, {"generator", "sensable"}};
  std::string buffer;
  for (const Texture& t : model.textures) {
    cv::Mat rgba(t.height, t.width, CV_8UC4, const_cast<std::uint8_t*>(t.rgba.data())), bgra;
    cv::cvtColor(rgba, bgra, cv::COLOR_RGBA2BGRA);
    std::vector<unsigned char> png;
    cv::imencode(".png", bgra, png);
    const int view = addView(gltf, buffer, png.data(), png.size(), 0);
    gltf["images"].push_back({{"bufferView", view}, {"mimeType", "image/png"}, {"name", t.name}});
    gltf["textures"].push_back({{"source", int(gltf["images"].size()) - 1}, {"sampler", 0}});
  }
  if (!model.textures.empty()) gltf["samplers"] = json::array({{{"magFilter", 9729}, {"minFilter", 9729}, {"wrapS", 10497}, {"wrapT", 10497}}});
  for (const Material& m : model.materials) {
    json pbr = {{"baseColorFactor", {m.base_color.x(), m.base_color.y(), m.base_color.z(), m.base_color.w()}},
                {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}};
    if (m.texture >= 0) pbr["baseColorTexture"] = {{"index", m.texture}};
    gltf["materials"].push_back({{"name", m.name}, {"pbrMetallicRoughness", pbr}});
  }
  json node_list = json::array();
  for (std::size_t n = 0; n < model.nodes.size(); ++n) {
    const Eigen::Affine3f to_model = model.modelFromNode(int(n));
    for (int mesh_index : model.nodes[n].meshes) {
      const Mesh& mesh = model.meshes[std::size_t(mesh_index)];
      std::vector<float> positions, normals;
      Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
      for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const Eigen::Vector3f p = to_model * mesh.positions[i];
        positions.insert(positions.end(), {p.x(), p.y(), p.z()});
        lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
        if (i < mesh.normals.size()) {
          const Eigen::Vector3f nrm = (to_model.linear() * mesh.normals[i]).normalized();
          normals.insert(normals.end(), {nrm.x(), nrm.y(), nrm.z()});
        }
      }
      json attributes;
      const int pos = addAccessor(gltf, addView(gltf, buffer, positions.data(), positions.size() * 4, 34962), 5126, mesh.positions.size(), "VEC3");
      gltf["accessors"][std::size_t(pos)]["min"] = {lo.x(), lo.y(), lo.z()};
      gltf["accessors"][std::size_t(pos)]["max"] = {hi.x(), hi.y(), hi.z()};
      attributes["POSITION"] = pos;
      if (!normals.empty())
        attributes["NORMAL"] = addAccessor(gltf, addView(gltf, buffer, normals.data(), normals.size() * 4, 34962), 5126, mesh.normals.size(), "VEC3");
      if (!mesh.uvs.empty())
        attributes["TEXCOORD_0"] =
            addAccessor(gltf, addView(gltf, buffer, mesh.uvs.data(), mesh.uvs.size() * 8, 34962), 5126, mesh.uvs.size(), "VEC2");
      json primitive = {{"attributes", attributes}, {"mode", 4},
                        {"indices", addAccessor(gltf, addView(gltf, buffer, mesh.indices.data(), mesh.indices.size() * 4, 34963), 5125,
                                                mesh.indices.size(), "SCALAR")}};
      if (mesh.material >= 0) primitive["material"] = mesh.material;
      gltf["meshes"].push_back({{"name", mesh.name}, {"primitives", json::array({primitive})}});
      gltf["nodes"].push_back({{"name", mesh.name}, {"mesh", int(gltf["meshes"].size()) - 1}});
      node_list.push_back(int(gltf["nodes"].size()) - 1);
    }
  }
  if (node_list.empty()) throw InputError(path, "model", "has no meshes to write");
  gltf["scenes"] = json::array({{{"nodes", node_list}}});
  gltf["scene"] = 0;
  gltf["buffers"] = json::array({{{"byteLength", buffer.size()}, {"uri", "data:application/octet-stream;base64," + base64(buffer.data(), buffer.size())}}});
  if (!writeFileAtomically(path, gltf.dump(1) + "\n")) throw InputError(path, "output", "cannot be written");
}

}  // namespace sensable::render
