#include "engine/render/model.h"

namespace sensable::render {

void Bounds::add(const Eigen::Vector3f& p) {
  if (empty) {
    min = max = p;
    empty = false;
    return;
  }
  min = min.cwiseMin(p);
  max = max.cwiseMax(p);
}

Eigen::Affine3f Model::modelFromNode(int node) const {
  Eigen::Affine3f t = Eigen::Affine3f::Identity();
  // Parents precede children in no particular order, so walk up.
  for (int n = node; n >= 0; n = nodes[static_cast<std::size_t>(n)].parent) t = nodes[static_cast<std::size_t>(n)].local * t;
  return t;
}

std::size_t Model::vertexCount() const {
  std::size_t n = 0;
  for (const Node& node : nodes)
    for (int m : node.meshes) n += meshes[static_cast<std::size_t>(m)].positions.size();
  return n;
}

std::size_t Model::triangleCount() const {
  std::size_t n = 0;
  for (const Node& node : nodes)
    for (int m : node.meshes) n += meshes[static_cast<std::size_t>(m)].triangleCount();
  return n;
}

std::vector<Eigen::Vector3f> Model::trianglePositions() const {
  std::vector<Eigen::Vector3f> out;
  out.reserve(3 * triangleCount());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Eigen::Affine3f t = modelFromNode(static_cast<int>(i));
    for (int m : nodes[i].meshes) {
      const Mesh& mesh = meshes[static_cast<std::size_t>(m)];
      for (std::size_t k = 0; k + 2 < mesh.indices.size(); k += 3)
        for (std::size_t c = 0; c < 3; ++c) out.push_back(t * mesh.positions[mesh.indices[k + c]]);
    }
  }
  return out;
}

Bounds Model::bounds() const {
  Bounds b;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Eigen::Affine3f t = modelFromNode(static_cast<int>(i));
    for (int m : nodes[i].meshes)
      for (const Eigen::Vector3f& p : meshes[static_cast<std::size_t>(m)].positions) b.add(t * p);
    for (int s : nodes[i].segments) {
      b.add(t * segments[static_cast<std::size_t>(s)].a);
      b.add(t * segments[static_cast<std::size_t>(s)].b);
    }
  }
  return b;
}

int Model::findNode(const std::string& name) const {
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace sensable::render
