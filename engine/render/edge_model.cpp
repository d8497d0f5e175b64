#include "engine/render/edge_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <unordered_map>

namespace sensable::render {
namespace {

struct Triangle {
  std::uint32_t v[3];  // welded vertex ids
  Eigen::Vector3f normal;
  bool smooth;
  int node;
};

// Welds positions that agree to within a grid step, so that faces meeting at an edge
// share its vertex ids even when each face stores its own copy of the corners.
class Welder {
 public:
  explicit Welder(float step) : step_(step) {}
  std::uint32_t id(const Eigen::Vector3f& p) {
    const Key k{std::llround(p.x() / step_), std::llround(p.y() / step_), std::llround(p.z() / step_)};
    const auto [it, inserted] = ids_.try_emplace(k, static_cast<std::uint32_t>(points_.size()));
    if (inserted) points_.push_back(p);
    return it->second;
  }
  const Eigen::Vector3f& point(std::uint32_t id) const { return points_[id]; }

 private:
  using Key = std::array<long long, 3>;
  float step_;
  std::map<Key, std::uint32_t> ids_;
  std::vector<Eigen::Vector3f> points_;
};

struct RawEdge {
  std::uint32_t a, b;
  ModelEdge edge;
};

bool collinear(const Eigen::Vector3f& d0, const Eigen::Vector3f& d1) {
  return d0.normalized().cross(d1.normalized()).norm() < 1e-4f && d0.dot(d1) > 0;
}

// Joins chains of collinear edges of one kind that meet at vertices used by no other
// edge of that kind (a face split into several triangles along a crease).
std::vector<ModelEdge> mergeCollinear(std::vector<RawEdge> raw) {
  std::unordered_multimap<std::uint32_t, std::size_t> at;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    at.emplace(raw[i].a, i);
    at.emplace(raw[i].b, i);
  }
  std::vector<bool> used(raw.size(), false);
  std::vector<ModelEdge> out;
  auto next = [&](std::size_t from, std::uint32_t vertex) -> long {
    if (at.count(vertex) != 2) return -1;
    const auto range = at.equal_range(vertex);
    for (auto it = range.first; it != range.second; ++it)
      if (it->second != from && !used[it->second] && raw[it->second].edge.kind == raw[from].edge.kind) return long(it->second);
    return -1;
  };
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (used[i]) continue;
    used[i] = true;
    RawEdge chain = raw[i];
    for (int side = 0; side < 2; ++side) {
      std::size_t current = i;
      while (true) {
        const std::uint32_t end = side == 0 ? chain.b : chain.a;
        const long n = next(current, end);
        if (n < 0) break;
        const RawEdge& e = raw[std::size_t(n)];
        const std::uint32_t far = e.a == end ? e.b : e.a;
        const Eigen::Vector3f& far_point = e.a == end ? e.edge.b : e.edge.a;
        const Eigen::Vector3f dir_chain = side == 0 ? Eigen::Vector3f(chain.edge.b - chain.edge.a) : Eigen::Vector3f(chain.edge.a - chain.edge.b);
        const Eigen::Vector3f end_point = side == 0 ? chain.edge.b : chain.edge.a;
        if (!collinear(dir_chain, far_point - end_point)) break;
        used[std::size_t(n)] = true;
        if (side == 0) chain.b = far, chain.edge.b = far_point;
        else chain.a = far, chain.edge.a = far_point;
        current = std::size_t(n);
      }
    }
    out.push_back(chain.edge);
  }
  return out;
}

}  // namespace

const char* edgeKindName(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::Crease: return "crease";
    case EdgeKind::Boundary: return "boundary";
    case EdgeKind::Segment: return "segment";
    case EdgeKind::Silhouette: return "silhouette";
  }
  return "?";
}

EdgeModel EdgeModel::build(const Model& model, const EdgeModelOptions& options) {
  const Bounds bounds = model.bounds();
  Welder welder(std::max(bounds.size().norm() * 1e-6f, 1e-9f));
  std::vector<Triangle> triangles;
  std::vector<RawEdge> segments;
  for (std::size_t n = 0; n < model.nodes.size(); ++n) {
    const Eigen::Affine3f t = model.modelFromNode(int(n));
    for (int m : model.nodes[n].meshes) {
      const Mesh& mesh = model.meshes[std::size_t(m)];
      for (std::size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
        Eigen::Vector3f p[3];
        Triangle tri;
        for (int c = 0; c < 3; ++c) {
          p[c] = t * mesh.positions[mesh.indices[k + std::size_t(c)]];
          tri.v[c] = welder.id(p[c]);
        }
        if (tri.v[0] == tri.v[1] || tri.v[1] == tri.v[2] || tri.v[0] == tri.v[2]) continue;  // degenerate
        tri.normal = (p[1] - p[0]).cross(p[2] - p[0]).normalized();
        tri.smooth = mesh.smooth;
        tri.node = int(n);
        triangles.push_back(tri);
      }
    }
    for (int s : model.nodes[n].segments) {
      const Segment& seg = model.segments[std::size_t(s)];
      ModelEdge e;
      e.a = t * seg.a;
      e.b = t * seg.b;
      e.kind = EdgeKind::Segment;
      e.node = int(n);
      const std::uint32_t a = welder.id(e.a), b = welder.id(e.b);
      if (a != b) segments.push_back({a, b, e});
    }
  }

  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>> faces_of_edge;
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t a = triangles[i].v[c], b = triangles[i].v[(c + 1) % 3];
      faces_of_edge[{std::min(a, b), std::max(a, b)}].push_back(i);
    }
  const float cos_crease = float(std::cos(options.crease_angle_deg * M_PI / 180.0));
  std::vector<RawEdge> kept;
  EdgeModel out;
  for (const auto& [key, faces] : faces_of_edge) {
    ModelEdge e;
    e.a = welder.point(key.first);
    e.b = welder.point(key.second);
    e.node = triangles[faces[0]].node;
    for (std::size_t f : faces) e.face_normals.push_back(triangles[f].normal);
    if (faces.size() == 1) {
      e.kind = EdgeKind::Boundary;
    } else if (faces.size() == 2 && triangles[faces[0]].smooth && triangles[faces[1]].smooth) {
      e.kind = EdgeKind::Silhouette;
      out.silhouette_candidates_.push_back(e);
      continue;
    } else if (faces.size() == 2 && e.face_normals[0].dot(e.face_normals[1]) >= cos_crease) {
      continue;  // a smooth or flat join
    } else {
      e.kind = EdgeKind::Crease;  // sharp, or three and more faces (non-manifold)
    }
    kept.push_back({key.first, key.second, e});
  }
  // An explicit segment along a face edge replaces it.
  std::map<std::pair<std::uint32_t, std::uint32_t>, bool> segment_keys;
  for (const RawEdge& s : segments) segment_keys[{std::min(s.a, s.b), std::max(s.a, s.b)}] = true;
  kept.erase(std::remove_if(kept.begin(), kept.end(),
                            [&](const RawEdge& e) { return segment_keys.count({std::min(e.a, e.b), std::max(e.a, e.b)}) > 0; }),
             kept.end());
  std::vector<ModelEdge> faces_edges = mergeCollinear(std::move(kept));

  if (faces_edges.size() >= 3) {
    std::vector<double> lengths;
    for (const ModelEdge& e : faces_edges) lengths.push_back(e.length());
    const double mean = std::accumulate(lengths.begin(), lengths.end(), 0.0) / double(lengths.size());
    double var = 0;
    for (double l : lengths) var += (l - mean) * (l - mean);
    const double threshold = mean - options.short_edge_sigmas * std::sqrt(var / double(lengths.size())) - 1e-6 * mean;
    faces_edges.erase(std::remove_if(faces_edges.begin(), faces_edges.end(),
                                     [threshold](const ModelEdge& e) { return e.length() < threshold; }),
                      faces_edges.end());
  }
  out.edges_ = std::move(faces_edges);
  for (RawEdge& s : segments) out.edges_.push_back(std::move(s.edge));
  return out;
}

std::vector<ModelEdge> EdgeModel::silhouettes(const Eigen::Isometry3d& cam_T_obj) const {
  const Eigen::Vector3f eye = cam_T_obj.inverse().translation().cast<float>();
  std::vector<ModelEdge> out;
  for (const ModelEdge& e : silhouette_candidates_) {
    const Eigen::Vector3f to_eye = eye - 0.5f * (e.a + e.b);
    const bool front0 = e.face_normals[0].dot(to_eye) > 0, front1 = e.face_normals[1].dot(to_eye) > 0;
    if (front0 != front1) out.push_back(e);
  }
  return out;
}

std::vector<ModelEdge> EdgeModel::edgesAt(const Eigen::Isometry3d& cam_T_obj) const {
  std::vector<ModelEdge> out = edges_;
  const std::vector<ModelEdge> s = silhouettes(cam_T_obj);
  out.insert(out.end(), s.begin(), s.end());
  return out;
}

}  // namespace sensable::render
