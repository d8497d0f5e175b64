#pragma once
// Internal state of the front end, shared by frontend.cpp and frontend_passes.cpp.
#include <array>
#include <map>
#include <memory>
#include <vector>

#include "engine/gpu/pass_forms.h"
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

// A block-grid pass's pipeline and the lane layout it was specialised for
// (block_grid.glsl's LANES_DOWN), which its dispatch must match.
struct BlockPipeline {
  std::unique_ptr<gpu::ComputePipeline> pipeline;
  bool lanes_down = false;
};

// The passes whose lane layout is measured: every pass on block_grid.glsl.
inline constexpr const char* kBlockGridPasses[] = {"yuv_convert", "undistort", "gaussian_rows", "gaussian_columns",
                                                   "sobel", "canny_nms", "canny_edges"};

// Measures both lane layouts of each block-grid pass on a synthetic frame of
// `config`'s size and format, through two private front ends, and returns the
// faster per pass (form 0: lanes along rows, 1: lanes down a column).
std::map<std::string, gpu::MeasuredForm> measureLaneLayouts(gpu::Context& context, const FrontendConfig& config);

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
  // Each block-grid pass's form, by pass name: measured, cached or forced (passForms()).
  std::map<std::string, gpu::MeasuredForm> forms;
  std::map<std::string, gpu::MeasuredForm> chooseForms();
  bool lanesDown(const char* pass) const;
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

  BlockPipeline convert, remap, sobel, nms, edges;
  // Gaussian passes specialised per kernel radius, created when a sigma first needs them.
  std::map<int, BlockPipeline> rows, columns;
  const BlockPipeline& gaussianPipeline(bool columns_pass, int radius);
  std::unique_ptr<gpu::ComputePipeline> sweep;  // hysteresis
  std::unique_ptr<graph::FrameGraph> graph;
  std::uint32_t last_slot = 0;
  Rect last_roi;
  bool submitted = false;
};

}  // namespace sensable::image
