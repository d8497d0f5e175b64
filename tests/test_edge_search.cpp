// The control-node edge search: the CPU reference's semantics and its sub-pixel
// accuracy on known edges, and the GPU pass against it on a synthetic edge image,
// with and without the direction test.
#include <opencv2/imgproc.hpp>

#include <random>

#include "engine/gpu/resources.h"
#include "engine/graph/frame_graph.h"
#include "engine/render/renderer.h"
#include "engine/render/scene.h"
#include "engine/track/edge_search.h"
#include "tests/support/gpu_test.h"

using namespace sensable;

namespace {

// An odd number of words per row, wider than needed, so row addressing is exercised.
std::size_t wordsFor(int width) { return std::size_t(width + 31) / 32 + 3; }

// An 8-bit edge image as the search's bit plane, with the other images it may read.
struct SyntheticEdges {
  cv::Mat edges;                        // CV_8U, 0 / 255
  std::vector<std::uint32_t> bits;      // packEdgeBits of edges
  std::vector<std::uint32_t> gradient;  // int16 dx | dy << 16
  std::vector<std::uint16_t> magnitude; // packMagnitudeSector
  track::EdgeImage view() const {
    track::EdgeImage v{bits.data(), gradient.empty() ? nullptr : gradient.data(), magnitude.empty() ? nullptr : magnitude.data(),
                       edges.cols, edges.rows, std::size_t(edges.cols)};
    v.edge_words = wordsFor(edges.cols);
    return v;
  }
};

SyntheticEdges withBits(cv::Mat edges, std::vector<std::uint32_t> gradient = {}) {
  SyntheticEdges s;
  s.bits = track::packEdgeBits(edges.data, edges.cols, edges.rows, edges.step, wordsFor(edges.cols));
  s.edges = std::move(edges);
  s.gradient = std::move(gradient);
  return s;
}

// The edge images the front end would make of `image` (Canny on an already smooth image).
SyntheticEdges edgeImagesOf(const cv::Mat& image) {
  cv::Mat edges;
  cv::Canny(image, edges, 50, 150);
  SyntheticEdges s = withBits(edges);
  cv::Mat dx, dy;
  cv::Sobel(image, dx, CV_16S, 1, 0, 3, 1, 0, cv::BORDER_REPLICATE);
  cv::Sobel(image, dy, CV_16S, 0, 1, 3, 1, 0, cv::BORDER_REPLICATE);
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      const int gx = dx.at<std::int16_t>(y, x), gy = dy.at<std::int16_t>(y, x);
      s.gradient.push_back(std::uint32_t(std::uint16_t(gx)) | (std::uint32_t(std::uint16_t(gy)) << 16));
      s.magnitude.push_back(track::packMagnitudeSector(gx, gy));
    }
  return s;
}

SyntheticEdges drawEdges(int w, int h) {
  cv::Mat shapes = cv::Mat::zeros(h, w, CV_8U);
  cv::circle(shapes, {w / 3, h / 2}, h / 4, 200, cv::FILLED);
  cv::rectangle(shapes, cv::Rect(w / 2, h / 5, w / 3, h / 2), 120, cv::FILLED);
  cv::line(shapes, {0, h - 10}, {w - 1, h / 3}, 255, 3);
  cv::GaussianBlur(shapes, shapes, {5, 5}, 1.0);
  return edgeImagesOf(shapes);
}

// A straight step edge through (x0, h/2) with unit normal (cos a, sin a), drawn by
// area sampling (16x16 samples per pixel) and blurred like the front end's Gaussian.
cv::Mat stepEdge(int w, int h, double x0, double angle) {
  cv::Mat img(h, w, CV_32F);
  const double nx = std::cos(angle), ny = std::sin(angle);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int inside = 0;
      for (int sy = 0; sy < 16; ++sy)
        for (int sx = 0; sx < 16; ++sx)
          inside += ((x - 0.5 + (sx + 0.5) / 16 - x0) * nx + (y - 0.5 + (sy + 0.5) / 16 - h / 2.0) * ny) > 0;
      img.at<float>(y, x) = float(60 + 140 * inside / 256.0);
    }
  cv::GaussianBlur(img, img, {7, 7}, 1.0);
  cv::Mat out;
  img.convertTo(out, CV_8U);
  return out;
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
  const SyntheticEdges lines = withBits(edges, gradient);
  const track::EdgeImage image = lines.view();
  const std::vector<track::SearchNode> nodes{{45.3f, 20, 1, 0}, {45.3f, 20, 0, 1}, {99.0f, 20, 1, 0}};
  track::EdgeSearchOptions options;
  CHECK_THROWS_WITH(track::searchEdgesCpu(image, nodes, options), Catch::Contains("magnitude"));
  options.subpixel = false;  // each hit is its pixel centre's offset along the normal
  auto hits = track::searchEdgesCpu(image, nodes, options);
  REQUIRE(hits[0].count == 3);
  CHECK(hits[0].distance[0] == Approx(-1.3));  // 44.3 rounds to 44
  CHECK(hits[0].distance[1] == Approx(4.7));
  CHECK(hits[0].distance[2] == Approx(-5.3));
  CHECK(hits[1].count == 0);  // nothing along y
  CHECK(hits[2].count == 0);  // 49 to the left is past the 15 px cutoff; the image ends to the right
  options.check_direction = true;
  hits = track::searchEdgesCpu(image, nodes, options);
  REQUIRE(hits[0].count == 2);  // the edge at 44 has its gradient along y
  CHECK(hits[0].distance[0] == Approx(4.7));
  options.hypotheses = 1;
  CHECK(track::searchEdgesCpu(image, nodes, options)[0].count == 1);
  // A one-pixel, 8-connected line 20 degrees off horizontal: fixed unit steps along its
  // normal slip between its diagonal pixels from some nodes; the walk never does.
  cv::Mat slanted = cv::Mat::zeros(60, 100, CV_8U);
  cv::line(slanted, {0, 20}, {99, 20 + int(std::lround(99 * std::tan(20 * M_PI / 180)))}, 255, 1, cv::LINE_8);
  const float nx = float(-std::sin(20 * M_PI / 180)), ny = float(std::cos(20 * M_PI / 180));
  std::vector<track::SearchNode> across;
  for (int x = 10; x < 90; ++x) across.push_back({float(x) + 0.37f, 20.0f + float(x) * 0.364f - 6.1f, nx, ny});
  options = {};
  options.subpixel = false;
  int found = 0;
  for (const auto& hit : track::searchEdgesCpu(withBits(slanted).view(), across, options)) found += hit.count >= 1;
  CHECK(found == int(across.size()));
}

TEST_CASE("the sub-pixel step puts edges within a tenth of a pixel", "[track][search]") {
  const int w = 64, h = 48;
  for (const double angle_deg : {0.0, 20.0, 45.0, 70.0}) {
    const double angle = angle_deg * M_PI / 180;
    double sum_subpixel = 0, sum_pixel = 0, worst = 0;
    int count = 0;
    for (int i = 0; i < 10; ++i) {
      const double x0 = 30 + 0.1 * i;
      const SyntheticEdges s = edgeImagesOf(stepEdge(w, h, x0, angle));
      const float nx = float(std::cos(angle)), ny = float(std::sin(angle));
      std::vector<track::SearchNode> nodes;
      for (int k = -4; k <= 4; ++k)  // along the edge, 3.3 px in front of it
        nodes.push_back({float(x0 - ny * 2.1 * k - 3.3 * nx), float(h / 2.0 + nx * 2.1 * k - 3.3 * ny), nx, ny});
      track::EdgeSearchOptions options;
      options.hypotheses = 1;
      const auto fine = track::searchEdgesCpu(s.view(), nodes, options);
      options.subpixel = false;
      const auto coarse = track::searchEdgesCpu(s.view(), nodes, options);
      for (std::size_t n = 0; n < nodes.size(); ++n) {
        REQUIRE(fine[n].count == 1);
        REQUIRE(coarse[n].count == 1);
        sum_subpixel += std::abs(fine[n].distance[0] - 3.3);
        sum_pixel += std::abs(coarse[n].distance[0] - 3.3);
        worst = std::max(worst, std::abs(fine[n].distance[0] - 3.3));
        ++count;
      }
    }
    INFO("edge at " << angle_deg << " deg: mean error " << sum_subpixel / count << " px sub-pixel, " << sum_pixel / count
                    << " px at pixel centres; worst " << worst);
    CHECK(sum_subpixel / count < 0.1);
    CHECK(worst < 0.25);
    CHECK(sum_subpixel / count < 0.6 * sum_pixel / count);
  }
}

GPU_TEST_CASE("the GPU edge search and hidden-line test, on a depth render or by rays, equal the CPU reference",
              "[track][search][gpu]") {
  const int w = 240, h = 160;
  const SyntheticEdges s = drawEdges(w, h);
  gpu::Buffer edges(test::context(), VkDeviceSize(s.bits.size() * 4), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, gpu::MemoryUsage::HostUpload);
  std::memcpy(edges.mapped(), s.bits.data(), s.bits.size() * 4);
  gpu::Buffer gradient(test::context(), VkDeviceSize(w * h * 4), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, gpu::MemoryUsage::HostUpload);
  std::memcpy(gradient.mapped(), s.gradient.data(), s.gradient.size() * 4);
  gpu::Buffer magnitude(test::context(), VkDeviceSize(w * h * 2), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, gpu::MemoryUsage::HostUpload);
  std::memcpy(magnitude.mapped(), s.magnitude.data(), s.magnitude.size() * 2);
  gpu::Buffer depth_host(test::context(), VkDeviceSize(w * h * 4), VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryUsage::HostReadback);
  // The occluder: a box a metre away, covering the middle of the image; the depth render
  // is drawn inside a window that cuts through it.
  const render::Scene scene = render::parseScene(R"({"objects": [{"name": "box", "shape": {"type": "box", "size": [0.8, 0.5, 0.2]}}]})",
                                                 "box.json", ".");
  render::Renderer renderer(test::context(), {w, h, render::kRenderDepth});
  const int box = renderer.addModel(scene.models[0]);
  render::DepthPassFrame frame;
  frame.view = {{w, h, 200, 200, (w - 1) / 2.0, (h - 1) / 2.0, {}}, Eigen::Isometry3d::Identity(), 0.01, 100};
  frame.view.window = {40, 20, 200, 140};
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translation() = Eigen::Vector3d(0.05, 0, 1.0);
  frame.instances = {{box, at, 1}};
  const track::HiddenLineTest test_on{true, 0.01, 100, 0.01, frame.view.window, {200, 200, (w - 1) / 2.0, (h - 1) / 2.0}};
  std::vector<track::OccluderTriangle> triangles;  // the box's, in the camera frame, for the rays
  const std::vector<Eigen::Vector3f> corners = scene.models[0].trianglePositions();
  for (std::size_t k = 0; k < corners.size(); k += 3) {
    track::OccluderTriangle t;
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3f p = (at.cast<float>() * corners[k + std::size_t(c)]);
      auto& out = c == 0 ? t.a : (c == 1 ? t.b : t.c);
      out = {p.x(), p.y(), p.z(), 0};
    }
    triangles.push_back(t);
  }
  REQUIRE(triangles.size() == 12);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> px(-5, float(w) + 5), py(-5, float(h) + 5), angle(0, 6.2831853f), depth(0.5f, 2.0f);
  std::vector<track::SearchNode> nodes(700);
  for (auto& n : nodes) {
    const float a = angle(rng);
    n = {px(rng), py(rng), std::cos(a), std::sin(a), depth(rng)};
  }
  for (const bool direction : {false, true})
  for (const bool hidden_line_on : {true, false})
  for (const bool rays : {false, true}) {
    INFO("direction test " << direction << ", hidden-line test " << hidden_line_on << ", by rays " << rays);
    track::HiddenLineTest hidden_line = test_on;
    hidden_line.enabled = hidden_line_on;
    track::EdgeSearchOptions options;
    options.check_direction = direction;
    graph::FrameGraph g(test::context(), 1);
    track::EdgeSearch search(test::context(), 1000, options, 1, rays ? 64 : 0);
    const graph::ImageHandle depth_image = renderer.addDepthPass(g, "occluder_depth", [&]() -> const render::DepthPassFrame& { return frame; });
    search.addTo(g, search.importNodes(g),
                 {g.importBuffer("edges", {&edges}), g.importBuffer("magnitude", {&magnitude}), g.importBuffer("gradient", {&gradient}),
                  depth_image, w, h, w, int(wordsFor(w))});
    struct Copy {
      graph::BufferHandle out;
    };
    const graph::BufferHandle depth_copy = g.importBuffer("depth_host", {&depth_host}, {true});
    g.addPass<Copy>(  // the render as the CPU reference sees it
        "read_depth", graph::PassKind::Transfer,
        [&](graph::PassBuilder& b, Copy& d) {
          b.read(depth_image, graph::Access::TransferRead);
          d.out = b.write(depth_copy, graph::Access::TransferWrite);
        },
        [&](const Copy& d, graph::PassContext& ctx) {
          VkBufferImageCopy region{};
          region.imageSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
          region.imageExtent = {std::uint32_t(w), std::uint32_t(h), 1};
          vkCmdCopyImageToBuffer(ctx.cmd(), ctx.image(depth_image), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, ctx.buffer(d.out), 1, &region);
        });
    g.compile();
    const std::uint32_t slot = g.beginFrame();
    search.setNodes(slot, nodes);
    search.setHiddenLine(hidden_line);
    if (rays) search.setOccluders(slot, triangles);
    g.execute();
    g.wait();
    const auto gpu_hits = search.hits(slot);
    track::EdgeImage image = s.view();
    image.depth = reinterpret_cast<const float*>(depth_host.mapped());
    image.hidden_line = hidden_line;
    const auto by_depth = track::searchEdgesCpu(image, nodes, options);
    if (rays) image.occluders = triangles;
    const auto cpu_hits = track::searchEdgesCpu(image, nodes, options);
    if (rays && hidden_line_on) {
      // The two tests agree wherever the render is drawn, but for nodes within a pixel
      // of the box's outline, where the render's pixel centres and the rays part.
      int inside = 0, agree = 0;
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        const auto& n = nodes[i];
        if (n.x < 42 || n.y < 22 || n.x > 197 || n.y > 137) continue;
        ++inside;
        agree += by_depth[i].hidden == cpu_hits[i].hidden;
      }
      INFO(agree << " of " << inside << " nodes inside the window have the same visibility by rays and by the render");
      CHECK(inside > 200);
      CHECK(agree >= inside - inside / 30);
    }
    REQUIRE(gpu_hits.size() == nodes.size());
    int same = 0, with_hits = 0, hidden = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      bool equal = gpu_hits[i].count == cpu_hits[i].count && gpu_hits[i].hidden == cpu_hits[i].hidden;
      for (int k = 0; equal && k < cpu_hits[i].count; ++k)
        equal = std::abs(gpu_hits[i].distance[std::size_t(k)] - cpu_hits[i].distance[std::size_t(k)]) < 1e-4f;
      same += equal;
      with_hits += cpu_hits[i].count > 0;
      hidden += cpu_hits[i].hidden;
    }
    INFO(same << " of " << nodes.size() << " nodes identical, " << with_hits << " with hits, " << hidden << " hidden");
    CHECK(with_hits > (direction ? 40 : 100));  // random normals rarely lie along the gradient
    if (hidden_line_on) {
      CHECK(hidden > 100);  // behind the box (inside the window, for the render)
      CHECK(hidden < (rays ? 450 : 350));
    } else {
      CHECK(hidden == 0);  // the test off: every node searched, the depth image unread
    }
    // A sample landing exactly half way between pixels may round either way after a
    // fused multiply-add; nothing else may differ.
    CHECK(same >= int(nodes.size()) - 3);
  }
}
