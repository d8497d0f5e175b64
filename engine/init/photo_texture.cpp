#include "engine/init/photo_texture.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <cmath>

#include "engine/core/error.h"
#include "engine/init/model_views.h"

namespace sensable::init {
namespace {

// Whether the model point `p` (camera frame) is the surface the photo shows at its pixel.
bool seen(const ModelView& depth, const geometry::CameraModel& c, const Eigen::Vector3d& p, double tolerance) {
  if (!(p.z() > 0)) return false;
  const int col = int(std::lround(c.fx * p.x() / p.z() + c.cx)), row = int(std::lround(c.fy * p.y() / p.z() + c.cy));
  if (col < 0 || row < 0 || col >= depth.width || row >= depth.height) return false;
  const float z = depth.depth[std::size_t(row) * std::size_t(depth.width) + std::size_t(col)];
  return std::isfinite(z) && p.z() <= z + tolerance * p.z();
}

}  // namespace

PhotoTextured photoTexture(gpu::Context& context, const render::Model& model, const geometry::CameraModel& camera,
                           const std::vector<std::uint8_t>& photo, int channels, const Eigen::Isometry3d& cam_T_obj,
                           const PhotoTextureOptions& options) {
  camera.validate("photo camera");
  if (channels != 1 && channels != 3) throw InputError("photo", "channels", "must be 1 (gray) or 3 (RGB)");
  if (photo.size() != std::size_t(camera.width) * std::size_t(camera.height) * std::size_t(channels))
    throw InputError("photo", "size", "does not match the camera's " + std::to_string(camera.width) + "x" + std::to_string(camera.height));
  if (options.subdivisions < 1 || options.subdivisions > 64) throw InputError("photo texture", "subdivisions", "must be in [1, 64]");
  const std::vector<Eigen::Vector3f> corners = model.trianglePositions();
  if (corners.empty()) throw InputError(model.source.empty() ? "photo texture" : model.source, "model", "has no triangles");

  // The model's own depth at the photo's pose, for self-occlusion.
  const ModelView depth = ModelViewRenderer(context, model, camera).render(cam_T_obj);
  PhotoTextured out;
  render::Model& m = out.model;
  m.source = model.source;
  render::Texture texture;
  texture.name = "photo";
  texture.width = camera.width, texture.height = camera.height;
  texture.rgba.resize(std::size_t(camera.width) * std::size_t(camera.height) * 4);
  for (std::size_t i = 0; i < std::size_t(camera.width) * std::size_t(camera.height); ++i) {
    for (int k = 0; k < 3; ++k) texture.rgba[4 * i + std::size_t(k)] = photo[channels * i + std::size_t(channels == 3 ? k : 0)];
    texture.rgba[4 * i + 3] = 255;
  }
  m.textures.push_back(std::move(texture));
  m.materials.push_back({"photo", {1, 1, 1, 1}, 0});
  m.materials.push_back({"unseen", {0.5f, 0.5f, 0.5f, 1}, -1});
  render::Mesh textured, unseen;
  textured.name = "photo", textured.material = 0;
  unseen.name = "unseen", unseen.material = 1;

  const cv::Mat k = (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  const cv::Mat dist(camera.distortion, true);
  cv::Mat rvec, rotation;
  cv::eigen2cv(Eigen::Matrix3d(cam_T_obj.linear()), rotation);
  cv::Rodrigues(rotation, rvec);
  const cv::Mat tvec = (cv::Mat_<double>(3, 1) << cam_T_obj.translation().x(), cam_T_obj.translation().y(), cam_T_obj.translation().z());
  const int n = options.subdivisions;
  for (std::size_t t = 0; t + 2 < corners.size(); t += 3) {
    const Eigen::Vector3f a = corners[t], b = corners[t + 1], c = corners[t + 2];
    const Eigen::Vector3d ca = cam_T_obj * a.cast<double>(), cb = cam_T_obj * b.cast<double>(), cc = cam_T_obj * c.cast<double>();
    const bool facing = (cb - ca).cross(cc - ca).dot(ca) < 0;  // counter-clockwise from outside
    // Seen: facing the camera, and its corners (pulled slightly inwards) and centre unhidden.
    bool visible = facing;
    const Eigen::Vector3d centre = (ca + cb + cc) / 3;
    const Eigen::Vector3d probes[4] = {centre, ca + 0.05 * (centre - ca), cb + 0.05 * (centre - cb), cc + 0.05 * (centre - cc)};
    for (const Eigen::Vector3d& p : probes) visible = visible && seen(depth, camera, p, options.depth_tolerance);
    render::Mesh& target = visible ? textured : unseen;
    // n x n sub-triangles over barycentric grid points.
    auto point = [&](int i, int j) { return Eigen::Vector3f(a + (b - a) * float(i) / float(n) + (c - a) * float(j) / float(n)); };
    const auto first = std::uint32_t(target.positions.size());
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) target.positions.push_back(point(i, j));
    auto index = [&](int i, int j) { return first + std::uint32_t(i * (n + 1) - i * (i - 1) / 2 + j); };
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        target.indices.insert(target.indices.end(), {index(i, j), index(i + 1, j), index(i, j + 1)});
        if (i + j + 1 < n) target.indices.insert(target.indices.end(), {index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)});
      }
    if (visible) {
      std::vector<cv::Point3f> grid;
      for (std::size_t v = first; v < target.positions.size(); ++v) grid.emplace_back(target.positions[v].x(), target.positions[v].y(), target.positions[v].z());
      std::vector<cv::Point2f> pixels;
      cv::projectPoints(grid, rvec, tvec, k, dist, pixels);
      // Texel centres: pixel (x, y) is at ((x + 0.5) / width, (y + 0.5) / height).
      for (const auto& p : pixels) textured.uvs.emplace_back((p.x + 0.5f) / float(camera.width), (p.y + 0.5f) / float(camera.height));
      ++out.seen_triangles;
    } else {
      ++out.unseen_triangles;
    }
  }
  if (out.seen_triangles == 0) throw InputError("photo texture", "pose", "the photo sees none of the model's triangles from this pose");
  render::Node node;
  node.name = model.nodes.empty() ? "model" : model.nodes[0].name;
  node.meshes.push_back(0);
  m.meshes.push_back(std::move(textured));
  if (!unseen.positions.empty()) {
    node.meshes.push_back(1);
    m.meshes.push_back(std::move(unseen));
  }
  m.nodes.push_back(node);
  return out;
}

}  // namespace sensable::init
