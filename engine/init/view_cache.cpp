#include "engine/init/view_cache.h"

#include <spdlog/spdlog.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>

#include "engine/core/atomic_file.h"

namespace sensable::init {
namespace {

constexpr char kMagic[8] = {'S', 'N', 'S', 'V', 'I', 'E', 'W', '1'};

// FNV-1a, 64 bits: a content key, not a security measure.
class Hash {
 public:
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) h_ = (h_ ^ p[i]) * 1099511628211ull;
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
  template <class T>
  void range(const std::vector<T>& v) {
    value(v.size());
    if (!v.empty()) bytes(v.data(), v.size() * sizeof(T));
  }
  std::uint64_t get() const { return h_; }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

class Reader {
 public:
  explicit Reader(const std::vector<char>& data) : data_(data) {}
  template <class T>
  bool get(T& v) {
    if (at_ + sizeof v > data_.size()) return false;
    std::memcpy(&v, data_.data() + at_, sizeof v);
    at_ += sizeof v;
    return true;
  }
  bool get(void* out, std::size_t size) {
    if (at_ + size > data_.size()) return false;
    std::memcpy(out, data_.data() + at_, size);
    at_ += size;
    return true;
  }
  bool done() const { return at_ == data_.size(); }

 private:
  const std::vector<char>& data_;
  std::size_t at_ = 0;
};

}  // namespace

std::string viewCacheKey(const render::Model& model, const geometry::CameraModel& camera, const ViewSphere& s, const SiftOptions& o) {
  Hash h;
  h.bytes(kMagic, sizeof kMagic);
  for (const render::Mesh& m : model.meshes) {
    h.range(m.indices);
    for (const auto& p : m.positions) h.bytes(p.data(), sizeof(float) * 3);
    for (const auto& uv : m.uvs) h.bytes(uv.data(), sizeof(float) * 2);
    h.value(m.material);
  }
  for (const render::Material& m : model.materials) h.bytes(m.base_color.data(), sizeof(float) * 4), h.value(m.texture);
  for (const render::Texture& t : model.textures) h.value(t.width), h.value(t.height), h.range(t.rgba);
  for (const render::Node& n : model.nodes) h.bytes(n.local.data(), sizeof(float) * 16), h.range(n.meshes), h.value(n.parent);
  h.value(camera.width), h.value(camera.height), h.value(camera.fx), h.value(camera.fy), h.value(camera.cx), h.value(camera.cy);
  h.value(s.views), h.value(s.min_elevation_deg), h.value(s.max_elevation_deg), h.value(s.min_azimuth_deg), h.value(s.max_azimuth_deg),
      h.value(s.fill);
  h.value(o.octave_layers), h.value(o.contrast_threshold), h.value(o.edge_threshold), h.value(o.sigma), h.value(o.upsample);
  h.value(o.max_features), h.value(o.capacity);  // both can change which features are kept
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h.get()));
  return text;
}

std::optional<std::vector<ViewFeatures>> loadViewFeatures(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  const std::vector<char> data((std::istreambuf_iterator<char>(in)), {});
  Reader r(data);
  char magic[8];
  std::uint32_t count = 0;
  if (!r.get(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof magic) != 0 || !r.get(count) || count > 4096) {
    spdlog::warn("view cache {} is not a view cache of this version; rebuilding it", path.string());
    return std::nullopt;
  }
  std::vector<ViewFeatures> views(count);
  for (ViewFeatures& v : views) {
    double m[16];
    std::uint32_t n = 0;
    if (!r.get(m, sizeof m) || !r.get(n) || n > (1u << 22)) {
      spdlog::warn("view cache {} is damaged; rebuilding it", path.string());
      return std::nullopt;
    }
    v.cam_T_obj.matrix() = Eigen::Map<const Eigen::Matrix4d>(m);
    v.features.descriptors.resize(n, 128);
    for (std::uint32_t i = 0; i < n; ++i) {
      float px[2], point[3];
      std::uint8_t d[128];
      if (!r.get(px, sizeof px) || !r.get(point, sizeof point) || !r.get(d, sizeof d)) return std::nullopt;
      v.features.points.emplace_back(px[0], px[1]);
      v.points.emplace_back(point[0], point[1], point[2]);
      for (int k = 0; k < 128; ++k) v.features.descriptors(Eigen::Index(i), k) = d[k];
    }
  }
  if (!r.done()) {
    spdlog::warn("view cache {} is damaged; rebuilding it", path.string());
    return std::nullopt;
  }
  return views;
}

bool saveViewFeatures(const std::filesystem::path& path, const std::vector<ViewFeatures>& views) {
  std::string out(kMagic, sizeof kMagic);
  put(out, std::uint32_t(views.size()));
  for (const ViewFeatures& v : views) {
    const Eigen::Matrix4d m = v.cam_T_obj.matrix();
    out.append(reinterpret_cast<const char*>(m.data()), sizeof(double) * 16);
    put(out, std::uint32_t(v.points.size()));
    for (std::size_t i = 0; i < v.points.size(); ++i) {
      put(out, v.features.points[i].x()), put(out, v.features.points[i].y());
      put(out, v.points[i].x()), put(out, v.points[i].y()), put(out, v.points[i].z());
      for (int k = 0; k < 128; ++k) put(out, std::uint8_t(v.features.descriptors(Eigen::Index(i), k)));
    }
  }
  if (writeFileAtomically(path, out)) return true;
  spdlog::warn("could not write the view cache {}", path.string());
  return false;
}

}  // namespace sensable::init
