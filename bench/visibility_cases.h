#pragma once
// Candidate viewpoints for the visibility tests and bench: cameras around a scene
// object at random distances, heights and bearings, aimed near it (some with the
// object partly or wholly out of the image), and optionally an "arm" box placed on
// some lines of sight as a candidate's extra instance (the robot's own link).
#include <string>
#include <vector>

#include "engine/render/scene.h"
#include "engine/visibility/visibility.h"

namespace sensable::bench {

struct ViewpointCases {
  unsigned seed = 1;
  // From the object's centre, in radii of the sphere around its bounds: a 1 m wide
  // stairs and a 10 cm can then fill the image alike.
  double min_distance = 1.5, max_distance = 8.0;
  // How far from the centre the camera aims, as a fraction of the distance in each
  // axis: 1 puts the object anywhere up to about the image's border (53 degrees wide).
  double aim_jitter = 1.0;
  double arm_probability = 0.5;  // a candidate gets the arm between it and the object
  int arm_model = -1;  // ExtraInstance::model of the arm; -1: no arm
};

// `count` viewpoints of the object at `target` (its world-frame bounds' centre).
std::vector<visibility::Viewpoint> randomViewpoints(const render::Scene& scene, int target, int count, const ViewpointCases& cases);

// A 6 x 6 x 40 cm box, the size of a forearm, for ExtraInstance.
render::Model armModel();

// The camera used by both: 640x480, fx = fy = 640 (a 53 degree horizontal field of view,
// the thesis's Flea2 behind 4.8 mm).
geometry::CameraModel visibilityCamera();

}  // namespace sensable::bench
