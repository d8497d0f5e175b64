#pragma once
// The GPU edge search of the control nodes, as a frame-graph compute pass that reads
// the front end's Canny edges as bit planes, its packed gradient magnitude (for the sub-pixel step),
// its gradient when the direction test is on, and a depth render of the objects for
// the hidden-line test of each node; with a CPU reference that defines the same
// results. Doing the hidden-line test here, on a depth image drawn in the same graph
// or by casting rays at the objects' triangles, spares the tracker a depth readback
// and a queue round trip per outer iteration.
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
  float z = 0;           // camera-frame depth of its model point (the hidden-line test)
  float unused[3]{};     // the shader reads two vec4 per node
};
static_assert(sizeof(SearchNode) == 32);

// A node is hidden when the depth render is clearly nearer at its pixel and at the
// pixels one step either side along its normal (its edge's own faces lie on one side).
// Off, every node is searched and the depth image is not read: for nodes already
// tested this frame, such as the tracker's later outer iterations.
// The nearer surface comes from a depth render, or from the first triangle each ray
// through those pixels meets (for small models; see EdgeSearch's max_occluders).
struct HiddenLineTest {
  bool enabled = true;
  double near_plane = 0.01, far_plane = 100;  // of the depth render, whose values are buffer depth
  double tolerance = 0.01;                    // relative depth difference that hides a node
  std::array<int, 4> window{0, 0, 0, 0};      // where the render is defined (x0, y0, x1, y1); zero: whole image
  std::array<double, 4> intrinsics{0, 0, 0, 0};  // fx, fy, cx, cy of the node pixels, for the rays
};

// An occluding triangle for the ray-cast test: its corners in the camera frame.
struct OccluderTriangle {
  std::array<float, 4> a{}, b{}, c{};  // x, y, z; the fourth is unused
};
static_assert(sizeof(OccluderTriangle) == 48);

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
// A hidden node has no hits.
struct NodeHits {
  std::array<float, 4> distance{};
  int count = 0;
  bool hidden = false;
};

struct EdgeImage {
  // Edge pixels as bits: bit x % 32 of word y * edge_words + x / 32 (the front end's
  // Canny bit plane, image::Frontend::edgeWordsPerRow; packEdgeBits makes one).
  const std::uint32_t* edges = nullptr;
  const std::uint32_t* gradient = nullptr;  // int16 dx | dy << 16 per pixel, or null
  const std::uint16_t* magnitude = nullptr; // packMagnitudeSector per pixel (needed for sub-pixel)
  int width = 0, height = 0;
  std::size_t stride = 0;  // entries per row of gradient and magnitude
  std::size_t edge_words = 0;  // words per row of edges
  // Where the edges are valid (the front end's region of interest): x0, y0, x1, y1;
  // all zero means the whole image.
  std::array<int, 4> roi{0, 0, 0, 0};
  const float* depth = nullptr;  // buffer depth, width x height, tightly packed; null or the test off: every node is visible
  std::span<const OccluderTriangle> occluders{};  // when not empty, rays are cast at these instead of reading depth
  HiddenLineTest hidden_line{};
};

// The front end's per-pixel word for non-maximum suppression: the L1 Sobel magnitude
// |dx| + |dy| in bits 0-13, and in bits 14-15 the sector whose neighbour pair Canny
// compares (cv::Canny's integer tan 22.5° test): 0 along x, 1 along y, 2 the (1, 1)
// diagonal, 3 the (1, -1) one.
std::uint16_t packMagnitudeSector(int dx, int dy);

// An 8-bit edge image (nonzero on edges, `stride` bytes per row) as EdgeImage's bits,
// `words_per_row` words per row (at least (width + 31) / 32).
std::vector<std::uint32_t> packEdgeBits(const std::uint8_t* edges, int width, int height, std::size_t stride, std::size_t words_per_row);

std::vector<NodeHits> searchEdgesCpu(const EdgeImage& image, std::span<const SearchNode> nodes, const EdgeSearchOptions& options);

class EdgeSearch {
 public:
  // With max_occluders > 0 the hidden-line test casts rays at up to that many
  // triangles (setOccluders) and the search needs no depth image.
  EdgeSearch(gpu::Context& context, int max_nodes, const EdgeSearchOptions& options, std::uint32_t frames_in_flight,
             int max_occluders = 0);
  ~EdgeSearch();
  EdgeSearch(const EdgeSearch&) = delete;
  EdgeSearch& operator=(const EdgeSearch&) = delete;

  // Imports the per-slot node buffers (host visible) into `graph`: a host pass that
  // writes them declares HostWrite on this handle and hands the new version to addTo.
  graph::BufferHandle importNodes(graph::FrameGraph& graph);
  // What the search reads: the front end's Canny bit plane ("edge_bits", edge_words
  // words per row), its images `stride` pixels wide (the packed magnitude, which may be
  // invalid unless sub-pixel is on; the (dx, dy) image, which may be invalid unless
  // the direction test is on), and the
  // depth render of the objects for the hidden-line test (a D32 image, width x height,
  // bound even while setHiddenLine turns the test off; unused with occluders).
  struct Inputs {
    graph::BufferHandle edges, magnitude, gradient;
    graph::ImageHandle depth;
    int width = 0, height = 0, stride = 0, edge_words = 0;
  };
  // Adds the search pass to `graph`, which must not be compiled yet. It writes its
  // hits straight into a host-visible buffer, whose handle it returns for a host pass
  // that reads them.
  graph::BufferHandle addTo(graph::FrameGraph& graph, graph::BufferHandle nodes, const Inputs& inputs);
  // The nodes of the frame about to be executed in `slot` (FrameGraph::beginFrame's),
  // before execute() or from a host pass ahead of the search.
  void setNodes(std::uint32_t slot, std::span<const SearchNode> nodes);
  // The rectangle of valid edges for the next searches (x0, y0, x1, y1; default the
  // whole image): pixels outside count as no edge.
  void setRoi(int x0, int y0, int x1, int y1);
  // The depth render's planes and window, or the rays' intrinsics, for the next searches.
  void setHiddenLine(const HiddenLineTest& test);
  // The triangles the rays of the frame in `slot` are cast at (ray-cast searches only).
  void setOccluders(std::uint32_t slot, std::span<const OccluderTriangle> triangles);
  // The hits of the search last run in `slot`, once it has completed (after wait(), or
  // in a host pass after the readback).
  std::vector<NodeHits> hits(std::uint32_t slot) const;
  const EdgeSearchOptions& options() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sensable::track
