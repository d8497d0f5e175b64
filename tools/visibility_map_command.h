#pragma once
// `sensable visibility-map SCENE.json --target NAME -o MAP.png`: the visibility cost
// for four torso yaws, the occlusion cost and the predicted translation deviation over
// the floor, as panels in one PNG (thesis Figs. 8.4, 8.5, 8.15), and the grids as .npy
// or CSV (engine/visibility/visibility_map.h).
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace sensable::tools {

struct VisibilityMapCommandOptions {
  std::string scene, target, out, grids, camera, device;
  double camera_height = 1.4, cell = 0.1;
  std::vector<double> area;  // x0, y0, x1, y1; empty: 3 m around the target
  std::vector<double> yaws = {0, 90, 180, 270};
};

void addVisibilityMapOptions(CLI::App& app, VisibilityMapCommandOptions& options);
int runVisibilityMap(const VisibilityMapCommandOptions& options);

}  // namespace sensable::tools
