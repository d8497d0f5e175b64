// glTF 2.0 (.gltf with external or embedded buffers and images, .glb) through
// Debian's shared tinygltf; images are decoded with OpenCV. Triangle primitives
// (lists, strips, fans) become meshes, line primitives model segments; node
// transforms (matrix or TRS) build the hierarchy of the default scene.
#include <tiny_gltf.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstring>

#include "engine/core/error.h"
#include "engine/render/model_loaders.h"

namespace sensable::render {
namespace {

bool decodeImage(tinygltf::Image* image, const int, std::string* err, std::string*, int, int, const unsigned char* bytes,
                 int size, void*) {
  const cv::Mat encoded(1, size, CV_8U, const_cast<unsigned char*>(bytes));
  const cv::Mat decoded = cv::imdecode(encoded, cv::IMREAD_UNCHANGED);
  if (decoded.empty()) {
    *err = "image '" + image->name + image->uri + "' cannot be decoded";
    return false;
  }
  cv::Mat rgba;
  if (decoded.channels() == 1) cv::cvtColor(decoded, rgba, cv::COLOR_GRAY2RGBA);
  else if (decoded.channels() == 3) cv::cvtColor(decoded, rgba, cv::COLOR_BGR2RGBA);
  else cv::cvtColor(decoded, rgba, cv::COLOR_BGRA2RGBA);
  if (rgba.depth() != CV_8U) rgba.convertTo(rgba, CV_8U, 1.0 / 257);
  image->width = rgba.cols;
  image->height = rgba.rows;
  image->component = 4;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image->image.assign(rgba.data, rgba.data + rgba.total() * 4);
  return true;
}

class Reader {
 public:
  Reader(const tinygltf::Model& gltf, std::string path) : gltf_(gltf), path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& problem) const { throw ParseError(path_, 0, problem); }

  // Element i of an accessor as up to four doubles (normalised integers scaled to [0, 1]).
  std::vector<std::array<double, 4>> read(int accessor_index, int components, const char* what) const {
    if (accessor_index < 0 || accessor_index >= int(gltf_.accessors.size()))
      fail(std::string(what) + ": accessor " + std::to_string(accessor_index) + " does not exist");
    const tinygltf::Accessor& a = gltf_.accessors[std::size_t(accessor_index)];
    if (tinygltf::GetNumComponentsInType(std::uint32_t(a.type)) != components)
      fail(std::string(what) + ": accessor " + std::to_string(accessor_index) + " has the wrong element type");
    std::vector<std::array<double, 4>> out(a.count, std::array<double, 4>{0, 0, 0, 0});
    if (a.bufferView < 0) return out;  // all zeros by the specification
    if (a.bufferView >= int(gltf_.bufferViews.size())) fail(std::string(what) + ": buffer view does not exist");
    const tinygltf::BufferView& view = gltf_.bufferViews[std::size_t(a.bufferView)];
    if (view.buffer < 0 || view.buffer >= int(gltf_.buffers.size())) fail(std::string(what) + ": buffer does not exist");
    const std::vector<unsigned char>& data = gltf_.buffers[std::size_t(view.buffer)].data;
    const int component_bytes = tinygltf::GetComponentSizeInBytes(std::uint32_t(a.componentType));
    if (component_bytes <= 0) fail(std::string(what) + ": unknown component type");
    const int stride = a.ByteStride(view);
    if (stride <= 0) fail(std::string(what) + ": invalid byte stride");
    const std::size_t element_bytes = std::size_t(component_bytes) * std::size_t(components);
    const std::size_t first = view.byteOffset + a.byteOffset;
    if (a.count > 0 && (first + (a.count - 1) * std::size_t(stride) + element_bytes > view.byteOffset + view.byteLength ||
                        view.byteOffset + view.byteLength > data.size()))
      fail(std::string(what) + ": accessor " + std::to_string(accessor_index) + " runs past its buffer");
    for (std::size_t i = 0; i < a.count; ++i) {
      const unsigned char* p = data.data() + first + i * std::size_t(stride);
      for (int c = 0; c < components; ++c) out[i][std::size_t(c)] = component(p + c * component_bytes, a.componentType, a.normalized);
    }
    return out;
  }

  std::vector<std::uint32_t> indices(int accessor_index, std::size_t vertex_count) const {
    std::vector<std::uint32_t> out;
    if (accessor_index < 0) {
      for (std::size_t i = 0; i < vertex_count; ++i) out.push_back(std::uint32_t(i));
      return out;
    }
    for (const auto& v : read(accessor_index, 1, "indices")) {
      if (v[0] < 0 || v[0] >= double(vertex_count)) fail("an index points past the primitive's vertices");
      out.push_back(std::uint32_t(v[0]));
    }
    return out;
  }

 private:
  static double component(const unsigned char* p, int type, bool normalized) {
    auto get = [p](auto v) {
      std::memcpy(&v, p, sizeof v);
      return v;
    };
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: return get(float{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? get(std::uint8_t{}) / 255.0 : get(std::uint8_t{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return normalized ? get(std::uint16_t{}) / 65535.0 : get(std::uint16_t{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return get(std::uint32_t{});
      case TINYGLTF_COMPONENT_TYPE_BYTE: return normalized ? std::max(get(std::int8_t{}) / 127.0, -1.0) : get(std::int8_t{});
      case TINYGLTF_COMPONENT_TYPE_SHORT: return normalized ? std::max(get(std::int16_t{}) / 32767.0, -1.0) : get(std::int16_t{});
      default: return 0;
    }
  }

  const tinygltf::Model& gltf_;
  std::string path_;
};

// Triangles of a primitive's index list in its mode; empty for non-triangle modes.
std::vector<std::uint32_t> triangles(const std::vector<std::uint32_t>& idx, int mode) {
  std::vector<std::uint32_t> out;
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    out.assign(idx.begin(), idx.begin() + std::ptrdiff_t(idx.size() / 3 * 3));
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (std::size_t i = 2; i < idx.size(); ++i)
      out.insert(out.end(), i % 2 ? std::initializer_list<std::uint32_t>{idx[i - 1], idx[i - 2], idx[i]}
                                  : std::initializer_list<std::uint32_t>{idx[i - 2], idx[i - 1], idx[i]});
  } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (std::size_t i = 2; i < idx.size(); ++i) out.insert(out.end(), {idx[0], idx[i - 1], idx[i]});
  }
  return out;
}

Eigen::Affine3f localTransform(const tinygltf::Node& n) {
  Eigen::Affine3f t = Eigen::Affine3f::Identity();
  if (n.matrix.size() == 16) {
    Eigen::Matrix4f m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = float(n.matrix[std::size_t(4 * c + r)]);  // column-major
    t.matrix() = m;
    return t;
  }
  if (n.translation.size() == 3) t.translate(Eigen::Vector3f(float(n.translation[0]), float(n.translation[1]), float(n.translation[2])));
  if (n.rotation.size() == 4)
    t.rotate(Eigen::Quaternionf(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2])).normalized());
  if (n.scale.size() == 3) t.scale(Eigen::Vector3f(float(n.scale[0]), float(n.scale[1]), float(n.scale[2])));
  return t;
}

}  // namespace

Model loadGltf(const std::string& path, const LoadOptions&) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&decodeImage, nullptr);
  tinygltf::Model gltf;
  std::string err, warn;
  const bool binary = path.size() >= 4 && (path.compare(path.size() - 4, 4, ".glb") == 0 || path.compare(path.size() - 4, 4, ".GLB") == 0);
  const bool ok = binary ? loader.LoadBinaryFromFile(&gltf, &err, &warn, path) : loader.LoadASCIIFromFile(&gltf, &err, &warn, path);
  if (!ok) {
    std::string problem = err.empty() ? "is not a valid glTF 2.0 file" : err;
    while (!problem.empty() && (problem.back() == '\n' || problem.back() == ' ')) problem.pop_back();
    throw ParseError(path, 0, problem);
  }
  const Reader reader(gltf, path);
  Model model;
  model.source = path;
  for (std::size_t i = 0; i < gltf.images.size(); ++i) {
    const tinygltf::Image& im = gltf.images[i];
    // tinygltf only warns about a missing or undecodable image; a model without its
    // texture is not what the file describes.
    if (im.width <= 0 || im.height <= 0 || im.image.size() != std::size_t(im.width) * std::size_t(im.height) * 4)
      reader.fail("image " + std::to_string(i) + (im.uri.empty() ? std::string() : " ('" + im.uri.substr(0, 80) + "')") +
                  " could not be loaded" + (warn.empty() ? std::string() : ": " + warn.substr(0, warn.find('\n'))));
    model.textures.push_back({im.name.empty() ? im.uri : im.name, im.width, im.height, im.image});
  }
  for (const tinygltf::Material& m : gltf.materials) {
    Material mat;
    mat.name = m.name;
    const auto& f = m.pbrMetallicRoughness.baseColorFactor;
    if (f.size() == 4) mat.base_color = Eigen::Vector4f(float(f[0]), float(f[1]), float(f[2]), float(f[3]));
    const int tex = m.pbrMetallicRoughness.baseColorTexture.index;
    if (tex >= 0) {
      if (tex >= int(gltf.textures.size())) reader.fail("material '" + m.name + "' names a texture that does not exist");
      const int source = gltf.textures[std::size_t(tex)].source;
      if (source < 0 || source >= int(model.textures.size())) reader.fail("texture " + std::to_string(tex) + " has no image");
      mat.texture = source;
    }
    model.materials.push_back(mat);
  }
  // Each glTF mesh becomes one render mesh per primitive.
  std::vector<std::vector<int>> meshes_of(gltf.meshes.size());
  std::vector<std::vector<int>> segments_of(gltf.meshes.size());
  for (std::size_t mi = 0; mi < gltf.meshes.size(); ++mi) {
    const tinygltf::Mesh& gm = gltf.meshes[mi];
    for (std::size_t pi = 0; pi < gm.primitives.size(); ++pi) {
      const tinygltf::Primitive& prim = gm.primitives[pi];
      const auto position = prim.attributes.find("POSITION");
      if (position == prim.attributes.end()) reader.fail("mesh '" + gm.name + "' has a primitive without POSITION");
      const auto pos = reader.read(position->second, 3, "POSITION");
      const auto idx = reader.indices(prim.indices, pos.size());
      if (prim.mode == TINYGLTF_MODE_LINE) {
        for (std::size_t i = 0; i + 1 < idx.size(); i += 2) {
          const auto& a = pos[idx[i]];
          const auto& b = pos[idx[i + 1]];
          segments_of[mi].push_back(int(model.segments.size()));
          model.segments.push_back({Eigen::Vector3f(float(a[0]), float(a[1]), float(a[2])),
                                    Eigen::Vector3f(float(b[0]), float(b[1]), float(b[2])), gm.name, {}});
        }
        continue;
      }
      Mesh mesh;
      mesh.name = gm.primitives.size() > 1 ? gm.name + "/" + std::to_string(pi) : gm.name;
      mesh.indices = triangles(idx, prim.mode);
      if (mesh.indices.empty()) continue;  // points and other modes give nothing to render or track
      for (const auto& p : pos) mesh.positions.emplace_back(float(p[0]), float(p[1]), float(p[2]));
      if (const auto n = prim.attributes.find("NORMAL"); n != prim.attributes.end()) {
        const auto normals = reader.read(n->second, 3, "NORMAL");
        if (normals.size() != pos.size()) reader.fail("mesh '" + gm.name + "': NORMAL and POSITION counts differ");
        for (const auto& v : normals) mesh.normals.emplace_back(float(v[0]), float(v[1]), float(v[2]));
      }
      if (const auto t = prim.attributes.find("TEXCOORD_0"); t != prim.attributes.end()) {
        const auto uvs = reader.read(t->second, 2, "TEXCOORD_0");
        if (uvs.size() != pos.size()) reader.fail("mesh '" + gm.name + "': TEXCOORD_0 and POSITION counts differ");
        for (const auto& v : uvs) mesh.uvs.emplace_back(float(v[0]), float(v[1]));
      }
      if (prim.material >= int(model.materials.size())) reader.fail("mesh '" + gm.name + "' names a material that does not exist");
      mesh.material = prim.material;
      meshes_of[mi].push_back(int(model.meshes.size()));
      model.meshes.push_back(std::move(mesh));
    }
  }
  // Nodes, depth first from the roots of the default scene (every parentless node
  // when the file has no scene); a node reached twice is an error, as glTF requires
  // a tree.
  std::vector<int> roots;
  if (!gltf.scenes.empty()) {
    const int scene = gltf.defaultScene >= 0 && gltf.defaultScene < int(gltf.scenes.size()) ? gltf.defaultScene : 0;
    roots = gltf.scenes[std::size_t(scene)].nodes;
  } else {
    std::vector<bool> is_child(gltf.nodes.size(), false);
    for (const auto& n : gltf.nodes)
      for (int c : n.children)
        if (c >= 0 && c < int(gltf.nodes.size())) is_child[std::size_t(c)] = true;
    for (std::size_t i = 0; i < gltf.nodes.size(); ++i)
      if (!is_child[i]) roots.push_back(int(i));
  }
  std::vector<bool> visited(gltf.nodes.size(), false);
  std::vector<std::pair<int, int>> stack;  // (glTF node, parent model node)
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, -1);
  while (!stack.empty()) {
    const auto [gi, parent] = stack.back();
    stack.pop_back();
    if (gi < 0 || gi >= int(gltf.nodes.size())) reader.fail("node " + std::to_string(gi) + " does not exist");
    if (visited[std::size_t(gi)]) reader.fail("node " + std::to_string(gi) + " appears twice in the hierarchy");
    visited[std::size_t(gi)] = true;
    const tinygltf::Node& gn = gltf.nodes[std::size_t(gi)];
    Node node;
    node.name = gn.name.empty() ? "node" + std::to_string(gi) : gn.name;
    node.parent = parent;
    node.local = localTransform(gn);
    if (gn.mesh >= 0) {
      if (gn.mesh >= int(gltf.meshes.size())) reader.fail("node '" + node.name + "' names a mesh that does not exist");
      node.meshes = meshes_of[std::size_t(gn.mesh)];
      node.segments = segments_of[std::size_t(gn.mesh)];
    }
    const int index = int(model.nodes.size());
    model.nodes.push_back(std::move(node));
    for (auto c = gn.children.rbegin(); c != gn.children.rend(); ++c) stack.emplace_back(*c, index);
  }
  return model;
}

}  // namespace sensable::render
