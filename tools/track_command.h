#pragma once
// `sensable track`: the model-based tracker over an image sequence.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "tools/init_command.h"

namespace sensable::tools {

struct TrackCommandOptions {
  std::vector<std::string> models, init_poses;
  std::vector<std::string> init_models;  // textured models for initialisation, per --model ("-": the model itself)
  ViewOptions views;                     // their rendered views
  bool reacquire = false;                // re-initialise objects lost for lost_frames frames
  int lost_frames = 5;
  std::string camera, images, video, yuv, yuv_format, size, timestamps, poses_out, overlay_dir, report, device, config;
  // Overrides of the configuration file (unset: keep).
  std::optional<double> node_spacing, process_noise;
  std::optional<int> cutoff, hypotheses, outer_iterations;
  bool moving_camera = false;
  int first = 0;
  double fps = 30;
};

void addTrackOptions(CLI::App& app, TrackCommandOptions& options);
int runTrack(const TrackCommandOptions& options);

}  // namespace sensable::tools
