#pragma once
// One in-memory model for every loader (glTF, ViSP .cao, VRML .wrl) and every
// consumer (edge model, raster passes, scenes): triangle meshes with optional
// normals and texture coordinates, materials and RGBA textures, a node hierarchy
// whose names are the model's parts, and explicit 3D segments.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace sensable::render {

struct Texture {
  std::string name;
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // row-major, 4 bytes per texel
};

struct Material {
  std::string name;
  Eigen::Vector4f base_color{1, 1, 1, 1};  // linear RGBA; multiplies the texture
  int texture = -1;                        // index into Model::textures, -1: none
};

// Free-form key=value attributes a format attaches to a face or line (ViSP's
// name=, useLod=, minLineLengthThreshold=, ...).
using Attributes = std::map<std::string, std::string>;

struct Mesh {
  std::string name;
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;  // per vertex, or empty (faces are flat)
  std::vector<Eigen::Vector2f> uvs;      // per vertex, or empty
  std::vector<std::uint32_t> indices;    // three per triangle, counter-clockwise seen from outside
  int material = -1;
  // A curved surface approximated by facets (a cylinder): its facet edges are never
  // creases, but they give silhouettes.
  bool smooth = false;
  Attributes attributes;
  std::size_t triangleCount() const { return indices.size() / 3; }
};

// An explicit model line (a .cao 3D line), in the frame of its node.
struct Segment {
  Eigen::Vector3f a, b;
  std::string name;
  Attributes attributes;
};

struct Node {
  std::string name;
  int parent = -1;  // index into Model::nodes; -1 for a root
  Eigen::Affine3f local = Eigen::Affine3f::Identity();
  std::vector<int> meshes;
  std::vector<int> segments;
};

struct Bounds {
  Eigen::Vector3f min{0, 0, 0}, max{0, 0, 0};
  bool empty = true;
  void add(const Eigen::Vector3f& p);
  Eigen::Vector3f size() const { return empty ? Eigen::Vector3f::Zero() : Eigen::Vector3f(max - min); }
};

struct Model {
  std::string source;  // the file it came from
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<Segment> segments;
  std::vector<Node> nodes;

  // The node's transform into the model frame (its parents' applied).
  Eigen::Affine3f modelFromNode(int node) const;
  // Vertex and triangle totals over every mesh instance placed by a node.
  std::size_t vertexCount() const;
  std::size_t triangleCount() const;
  // The corners of every triangle of every placed mesh, in the model frame, three per
  // triangle.
  std::vector<Eigen::Vector3f> trianglePositions() const;
  // Bounds of every placed vertex and segment end, in the model frame.
  Bounds bounds() const;
  // The node of that name, or -1.
  int findNode(const std::string& name) const;
};

}  // namespace sensable::render
