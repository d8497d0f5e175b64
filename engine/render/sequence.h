#pragma once
// Synthetic image sequences with ground truth: a scene rendered along a camera
// trajectory, written as PNG or raw YUV frames with the camera calibration (OpenCV
// YAML) and cam_T_obj of every tracked object per frame.
//
//   DIR/frames/000000.png (or .uyvy, .uyyvyy)   the frames
//   DIR/camera.yaml                             camera_matrix, distortion_coefficients, size
//   DIR/ground_truth.csv                        frame,time,object,tx,ty,tz,qx,qy,qz,qw (cam_T_obj)
//   DIR/trajectory.csv                          frame,time,tx,ty,tz,qx,qy,qz,qw (world_T_cam)
//   DIR/sequence.json                           what was rendered, with which options
//
// The directory is written under a temporary name and renamed when complete, so a
// failure leaves nothing behind.
#include <string>
#include <vector>

#include "engine/geometry/camera.h"
#include "engine/render/scene.h"
#include "engine/render/trajectory.h"

namespace sensable::gpu {
class Context;
}

namespace sensable::render {

struct SequenceOptions {
  geometry::CameraModel camera{640, 480, 600, 600, 319.5, 239.5, {}};  // distortion is applied in the image
  std::string format = "png";   // png | uyvy (4:2:2) | uyyvyy (IIDC 4:1:1)
  double noise_sigma = 0;       // Gaussian image noise, gray levels
  double motion_blur = 0;       // exposure as a fraction of the frame interval (0: none)
  double exposure_change = 0;   // relative gain amplitude, varying over 5 s
  bool occluder = false;        // a pole passing between the camera and the target
  bool overlay = false;         // draw the ground-truth model edges onto the frames
  unsigned seed = 1;
};

struct SequenceReport {
  int frames = 0;
  double seconds_per_frame = 0;  // rendering and writing, median
};

SequenceReport writeSequence(gpu::Context& context, const Scene& scene, const std::vector<CameraSample>& trajectory,
                             const SequenceOptions& options, const std::string& directory);

// The point the trajectories look at: the centre of the tracked objects' bounds.
Eigen::Vector3d sceneTarget(const Scene& scene);

}  // namespace sensable::render
