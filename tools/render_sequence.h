#pragma once
// `sensable render-sequence SCENE TRAJECTORY -o DIR`: synthetic frames with ground truth.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace sensable::tools {

struct RenderSequenceOptions {
  std::string scene, trajectory, output, calibration, format = "png", device;
  int width = 640, height = 480;
  double fx = 600, fy = 600, cx = -1, cy = -1;  // cx, cy < 0: the image centre
  std::vector<double> distortion;
  double fps = 30, duration = 0, noise = 0, motion_blur = 0, exposure = 0;
  bool occluder = false, overlay = false;
  unsigned seed = 1;
};

void addRenderSequenceOptions(CLI::App& app, RenderSequenceOptions& options);
int runRenderSequence(const RenderSequenceOptions& options);

}  // namespace sensable::tools
