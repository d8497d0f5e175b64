#include "bench/sim_world.h"

#include <opencv2/core.hpp>

#include <algorithm>

#include "engine/render/procedural.h"
#include "engine/render/shapes.h"

namespace sensable::bench {

void addSensorNoise(cv::Mat& image, double sigma, cv::RNG& rng) {
  if (sigma <= 0) return;
  cv::Mat noise(image.size(), CV_MAKETYPE(CV_16S, image.channels()));
  rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
  cv::Mat sum;
  cv::add(image, noise, sum, cv::noArray(), noise.type());
  sum.convertTo(image, image.type());
}

render::Model singleMesh(render::Mesh mesh, const Eigen::Vector3f& rgb, const std::string& name, int texture) {
  render::Model m;
  mesh.material = 0;
  m.meshes.push_back(std::move(mesh));
  m.materials.push_back({name, Eigen::Vector4f(rgb.x(), rgb.y(), rgb.z(), 1), texture});
  m.nodes.push_back({name, -1, Eigen::Affine3f::Identity(), {0}, {}});
  return m;
}

render::Model floorModel(const Eigen::Vector2d& map_min, const Eigen::Vector2d& map_max) {
  render::TextureSpec texture;
  texture.type = "noise", texture.colour = {0.56f, 0.55f, 0.53f}, texture.colour2 = {0.44f, 0.44f, 0.43f};
  const Eigen::Vector2f lo = (map_min.array() - 10.0).cast<float>(), hi = (map_max.array() + 10.0).cast<float>();
  render::Mesh quad;
  render::appendPolygon(quad, {{lo.x(), lo.y(), 0}, {hi.x(), lo.y(), 0}, {hi.x(), hi.y(), 0}, {lo.x(), hi.y(), 0}});
  render::planarUvs(quad, 1.0f);
  render::Model floor = singleMesh(std::move(quad), {1, 1, 1}, "floor", 0);
  floor.textures.push_back(render::proceduralTexture(texture, "floor"));
  return floor;
}

render::Model obstacleModel(const maps::Obstacle& o) {
  render::Mesh mesh;
  for (const maps::ObstaclePiece& piece : o.pieces) {
    const float top = float(std::max(piece.top, 0.004));
    std::vector<Eigen::Vector3f> cap;
    for (const Eigen::Vector2d& p : piece.outline) cap.emplace_back(float(p.x()), float(p.y()), top);
    render::appendPolygon(mesh, cap);
    for (std::size_t i = 0; i < piece.outline.size(); ++i) {
      const Eigen::Vector2d &a = piece.outline[i], &b = piece.outline[(i + 1) % piece.outline.size()];
      render::appendPolygon(mesh, {{float(a.x()), float(a.y()), 0}, {float(b.x()), float(b.y()), 0},
                                   {float(b.x()), float(b.y()), top}, {float(a.x()), float(a.y()), top}});
    }
  }
  return singleMesh(std::move(mesh), {0.80f, 0.12f, 0.10f}, "marker " + o.name);
}

Eigen::Isometry3d placed(const maps::Pose2& p, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.x, p.y, z);
  t.linear() = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

}  // namespace sensable::bench
