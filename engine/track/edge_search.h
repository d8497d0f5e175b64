#pragma once
// The GPU edge search of the control nodes, as a frame-graph compute pass that reads
// the front end's edge image, its packed gradient magnitude (for the sub-pixel step)
// and its gradient when the direction test is on, with a CPU reference that defines
// the same results.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "engine/graph/resource.h"

namespace sensable::gpu {
class Context;
}
namespace sensable::graph {
class FrameGraph;
}

namespace sensable::track {

struct SearchNode {
  float x = 0, y = 0;    // pixel, undistorted image
  float nx = 0, ny = 0;  // unit edge normal in the image
};

struct EdgeSearchOptions {
  int cutoff = 15;       // pixels each way along the normal
  int hypotheses = 4;    // k nearest edges kept, 1..4
  bool check_direction = false;  // an edge counts only if its gradient is near the normal
  double max_angle_deg = 30;     // that test's tolerance
  // Refine each edge pixel to the parabola peak of the gradient magnitude across the
  // edge; off, a hit is its pixel centre's offset along the normal.
  bool subpixel = true;
};

// Signed distances along the normal of up to `hypotheses` edges, nearest first by
// the distance at which the ray enters their pixel (every pixel the ray crosses is
// visited, so a slanted one-pixel edge cannot be stepped over); count says how many.
struct NodeHits {
  std::array<float, 4> distance{};
  int count = 0;
};

struct EdgeImage {
  const std::uint8_t* edges = nullptr;      // 255 on edge pixels
  const std::uint32_t* gradient = nullptr;  // int16 dx | dy << 16 per pixel, or null
  const std::uint16_t* magnitude = nullptr; // packMagnitudeSector per pixel (needed for sub-pixel)
  int width = 0, height = 0;
  std::size_t stride = 0;  // bytes per row of edges, entries per row of gradient
  // Where the edges are valid (the front end's region of interest): x0, y0, x1, y1;
  // all zero means the whole image.
  std::array<int, 4> roi{0, 0, 0, 0};
};

// The front end's per-pixel word for non-maximum suppression: the L1 Sobel magnitude
// |dx| + |dy| in bits 0-13, and in bits 14-15 the sector whose neighbour pair Canny
// compares (cv::Canny's integer tan 22.5° test): 0 along x, 1 along y, 2 the (1, 1)
// diagonal, 3 the (1, -1) one.
std::uint16_t packMagnitudeSector(int dx, int dy);

std::vector<NodeHits> searchEdgesCpu(const EdgeImage& image, std::span<const SearchNode> nodes, const EdgeSearchOptions& options);

class EdgeSearch {
 public:
  EdgeSearch(gpu::Context& context, int max_nodes, const EdgeSearchOptions& options, std::uint32_t frames_in_flight);
  ~EdgeSearch();
  EdgeSearch(const EdgeSearch&) = delete;
  EdgeSearch& operator=(const EdgeSearch&) = delete;

  // Imports the per-slot node buffers (host visible) into `graph`: a host pass that
  // writes them declares HostWrite on this handle and hands the new version to addTo.
  graph::BufferHandle importNodes(graph::FrameGraph& graph);
  // The front-end images the search reads, all `stride` pixels wide: the 8-bit edge
  // image; the packed magnitude (may be invalid unless sub-pixel is on); the (dx, dy)
  // image (may be invalid unless the direction test is on).
  struct Inputs {
    graph::BufferHandle edges, magnitude, gradient;
    int width = 0, height = 0, stride = 0;
  };
  // Adds the search pass and the readback of its hits to `graph`, which must not be
  // compiled yet. Returns the host-visible hits buffer's handle, for a host pass that
  // reads them.
  graph::BufferHandle addTo(graph::FrameGraph& graph, graph::BufferHandle nodes, const Inputs& inputs);
  // The nodes of the frame about to be executed in `slot` (FrameGraph::beginFrame's),
  // before execute() or from a host pass ahead of the search.
  void setNodes(std::uint32_t slot, std::span<const SearchNode> nodes);
  // The rectangle of valid edges for the next searches (x0, y0, x1, y1; default the
  // whole image): pixels outside count as no edge.
  void setRoi(int x0, int y0, int x1, int y1);
  // The hits of the search last run in `slot`, once it has completed (after wait(), or
  // in a host pass after the readback).
  std::vector<NodeHits> hits(std::uint32_t slot) const;
  const EdgeSearchOptions& options() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sensable::track
