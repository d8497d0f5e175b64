#pragma once
// `sensable bench render`: frames per second of textured rendering of a scene along
// the semicircle trajectory, with the frame graph's per-pass times.
#include <string>

namespace sensable::bench {

struct RenderBenchOptions {
  std::string scene = std::string(SENSABLE_SCENES_DIR) + "/stairs_brick.json";
  int width = 640, height = 480;
  int frames = 60;
  std::string device;
  std::string json_path = "render_bench.json";
};

int runRenderBench(const RenderBenchOptions& options);

}  // namespace sensable::bench
