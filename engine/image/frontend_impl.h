#pragma once
// Internal state of the front end, shared by frontend.cpp and frontend_passes.cpp.
#include <array>
#include <map>
#include <memory>
#include <vector>

#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/graph/frame_graph.h"
#include "engine/image/frontend.h"
#include "engine/image/undistort_map.h"

namespace sensable::image {

// Half-open pixel rectangle.
struct Rect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

// The rectangles each pass works on this frame: the ROI grown by the halo the later
// passes read, so results inside the ROI equal full-frame processing.
struct PassRects {
  Rect convert, undistort, rows, columns, sobel, classes;
};

struct Frontend::Impl {
  Impl(gpu::Context& context, const FrontendConfig& config);
  void buildGraph();
  PassRects planRects() const;
  ImageView unpackClasses(const std::uint8_t* planes);

  gpu::Context& context;
  FrontendConfig config;
  int stride = 0;  // bytes per row of 8-bit images (width rounded up to 16)
  int plane_words = 0;  // words per row of the Canny bit planes (32 pixels per word, padded to 4 words)
  std::vector<std::uint8_t> classes_host;  // kOutputClasses unpacked from the bit planes
  bool undistort = false;
  bool lanes_down = false;  // block_grid.glsl's LANES_DOWN: on CPU devices
  UndistortMap map;
  CannyParams params;
  std::vector<std::uint32_t> half_kernel;
  std::optional<Rect> roi;
  PassRects rects;  // of the frame being recorded

  std::vector<gpu::Buffer> inputs;  // per slot, host visible
  std::size_t upload_bytes = 0;  // leading bytes of each frame the graph reads
  gpu::Buffer map_table;  // rows padded to the stride
  struct Readback {
    FrontendOutput output;
    std::vector<gpu::Buffer> buffers;  // per slot
    int bytes_per_pixel;
  };
  std::vector<Readback> readbacks;

  std::unique_ptr<gpu::ComputePipeline> convert, remap, sobel, nms, edges;
  // Gaussian passes specialised per kernel radius, created when a sigma first needs them.
  std::map<int, std::unique_ptr<gpu::ComputePipeline>> rows, columns;
  const gpu::ComputePipeline& gaussianPipeline(bool columns_pass, int radius);
  std::unique_ptr<gpu::ComputePipeline> sweep;  // hysteresis
  std::unique_ptr<graph::FrameGraph> graph;
  std::uint32_t last_slot = 0;
  Rect last_roi;
  bool submitted = false;
};

}  // namespace sensable::image
