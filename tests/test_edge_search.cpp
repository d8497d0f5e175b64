// The control-node edge search: the CPU reference's semantics, and the GPU pass
// against it on a synthetic edge image, with and without the direction test.
#include <opencv2/imgproc.hpp>

#include <random>

#include "engine/gpu/resources.h"
#include "engine/graph/frame_graph.h"
#include "engine/track/edge_search.h"
#include "tests/support/gpu_test.h"

using namespace sensable;

namespace {

struct SyntheticEdges {
  cv::Mat edges;                       // CV_8U, 0 / 255
  std::vector<std::uint32_t> gradient; // int16 dx | dy << 16
};

SyntheticEdges drawEdges(int w, int h) {
  SyntheticEdges s;
  cv::Mat shapes = cv::Mat::zeros(h, w, CV_8U);
  cv::circle(shapes, {w / 3, h / 2}, h / 4, 200, cv::FILLED);
  cv::rectangle(shapes, cv::Rect(w / 2, h / 5, w / 3, h / 2), 120, cv::FILLED);
  cv::line(shapes, {0, h - 10}, {w - 1, h / 3}, 255, 3);
  cv::Canny(shapes, s.edges, 50, 150);
  cv::Mat dx, dy;
  cv::Sobel(shapes, dx, CV_16S, 1, 0);
  cv::Sobel(shapes, dy, CV_16S, 0, 1);
  s.gradient.resize(std::size_t(w) * std::size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      s.gradient[std::size_t(y * w + x)] =
          std::uint32_t(std::uint16_t(dx.at<std::int16_t>(y, x))) | (std::uint32_t(std::uint16_t(dy.at<std::int16_t>(y, x))) << 16);
  return s;
}

}  // namespace

TEST_CASE("the CPU edge search finds the nearest edges on both sides, nearest first", "[track][search]") {
  cv::Mat edges = cv::Mat::zeros(40, 100, CV_8U);
  edges.col(50).setTo(255);
  edges.col(40).setTo(255);
  edges.col(44).setTo(255);
  std::vector<std::uint32_t> gradient(100 * 40, 0);
  for (int y = 0; y < 40; ++y) {
    gradient[std::size_t(y * 100 + 50)] = 100;                          // along x
    gradient[std::size_t(y * 100 + 40)] = 100;
    gradient[std::size_t(y * 100 + 44)] = std::uint32_t(100) << 16;     // along y: wrong for a horizontal normal
  }
  const track::EdgeImage image{edges.data, gradient.data(), 100, 40, 100};
  const std::vector<track::SearchNode> nodes{{45.3f, 20, 1, 0}, {45.3f, 20, 0, 1}, {99.0f, 20, 1, 0}};
  track::EdgeSearchOptions options;
  auto hits = track::searchEdgesCpu(image, nodes, options);
  REQUIRE(hits[0].count == 3);
  CHECK(hits[0].distance[0] == -1);  // 44.3 rounds to 44
  CHECK(hits[0].distance[1] == 5);
  CHECK(hits[0].distance[2] == -5);
  CHECK(hits[1].count == 0);  // nothing along y
  CHECK(hits[2].count == 0);  // 49 to the left is past the 15 px cutoff; the image ends to the right
  options.check_direction = true;
  hits = track::searchEdgesCpu(image, nodes, options);
  REQUIRE(hits[0].count == 2);  // the edge at 44 has its gradient along y
  CHECK(hits[0].distance[0] == 5);
  options.hypotheses = 1;
  CHECK(track::searchEdgesCpu(image, nodes, options)[0].count == 1);
}

GPU_TEST_CASE("the GPU edge search equals the CPU reference", "[track][search][gpu]") {
  const int w = 240, h = 160;
  const SyntheticEdges s = drawEdges(w, h);
  gpu::Buffer edges(test::context(), VkDeviceSize(w * h), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, gpu::MemoryUsage::HostUpload);
  std::memcpy(edges.mapped(), s.edges.data, std::size_t(w * h));
  gpu::Buffer gradient(test::context(), VkDeviceSize(w * h * 4), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, gpu::MemoryUsage::HostUpload);
  std::memcpy(gradient.mapped(), s.gradient.data(), s.gradient.size() * 4);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> px(-5, float(w) + 5), py(-5, float(h) + 5), angle(0, 6.2831853f);
  std::vector<track::SearchNode> nodes(700);
  for (auto& n : nodes) {
    const float a = angle(rng);
    n = {px(rng), py(rng), std::cos(a), std::sin(a)};
  }
  for (const bool direction : {false, true}) {
    INFO("direction test " << direction);
    track::EdgeSearchOptions options;
    options.check_direction = direction;
    graph::FrameGraph g(test::context(), 1);
    track::EdgeSearch search(test::context(), 1000, options, 1);
    search.addTo(g, search.importNodes(g), g.importBuffer("edges", {&edges}), g.importBuffer("gradient", {&gradient}), w, h, w);
    g.compile();
    const std::uint32_t slot = g.beginFrame();
    search.setNodes(slot, nodes);
    g.execute();
    g.wait();
    const auto gpu_hits = search.hits(slot);
    const auto cpu_hits = track::searchEdgesCpu({s.edges.data, s.gradient.data(), w, h, std::size_t(w)}, nodes, options);
    REQUIRE(gpu_hits.size() == nodes.size());
    int same = 0, with_hits = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      bool equal = gpu_hits[i].count == cpu_hits[i].count;
      for (int k = 0; equal && k < cpu_hits[i].count; ++k) equal = gpu_hits[i].distance[std::size_t(k)] == cpu_hits[i].distance[std::size_t(k)];
      same += equal;
      with_hits += cpu_hits[i].count > 0;
    }
    INFO(same << " of " << nodes.size() << " nodes identical, " << with_hits << " with hits");
    CHECK(with_hits > (direction ? 60 : 200));  // random normals rarely lie along the gradient
    // A sample landing exactly half way between pixels may round either way after a
    // fused multiply-add; nothing else may differ.
    CHECK(same >= int(nodes.size()) - 3);
  }
}
