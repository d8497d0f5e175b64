#pragma once
// The simulated world as the renderer draws it for the walking loop's sensors: a
// noise-textured gray floor reaching 10 m past the map, and each obstacle as a prism
// of its pieces topped by a red marker. Shared by the overhead camera and the
// robot's head sensors.
#include <Eigen/Geometry>

#include <string>

#include "engine/maps/obstacle.h"
#include "engine/render/model.h"

namespace cv {
class Mat;
class RNG;
}  // namespace cv

namespace sensable::bench {

// Adds zero-mean Gaussian noise of `sigma` levels to an 8-bit image of any channel
// count, saturating; nothing for a sigma of 0.
void addSensorNoise(cv::Mat& image, double sigma, cv::RNG& rng);

// A model of one mesh in one plain colour (optionally textured by the model's texture 0).
render::Model singleMesh(render::Mesh mesh, const Eigen::Vector3f& rgb, const std::string& name, int texture = -1);
// The floor: a gray noise texture over the map and 10 m around it, at z = 0.
render::Model floorModel(const Eigen::Vector2d& map_min, const Eigen::Vector2d& map_max);
// An obstacle as a prism of its pieces, at least 4 mm high so its top is never level
// with the floor; in the obstacle's own frame (place it at poseAt(t)).
render::Model obstacleModel(const maps::Obstacle& o);
// A planar pose as a rigid transform, `z` up.
Eigen::Isometry3d placed(const maps::Pose2& p, double z = 0);

}  // namespace sensable::bench
