// Device layer: memory sub-allocation, device ranking, graphics pipelines in the graph.
#include <cstring>

#include "engine/core/error.h"
#include "engine/gpu/descriptors.h"
#include "engine/gpu/device_selection.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/transfer.h"
#include "engine/graph/frame_graph.h"
#include "tests/support/gpu_test.h"

using namespace sensable;

GPU_TEST_CASE("memory allocator carves many resources from one block per memory type", "[gpu][memory]") {
  auto& mem = test::context().memory();
  const auto before = mem.stats();
  {
    std::vector<gpu::Buffer> buffers;
    for (int i = 0; i < 64; ++i)
      buffers.emplace_back(test::context(), 4096 + 256 * i, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::DeviceLocal);
    const auto during = mem.stats();
    CHECK(during.live_allocations == before.live_allocations + 64);
    CHECK(during.blocks <= before.blocks + 1);  // at most one new block for all 64 buffers
    for (std::size_t i = 1; i < buffers.size(); ++i) {
      const auto& a = buffers[i - 1].allocation();
      const auto& b = buffers[i].allocation();
      if (a.memory == b.memory) CHECK((a.offset + a.size <= b.offset || b.offset + b.size <= a.offset));
    }
  }
  const auto after = mem.stats();
  CHECK(after.live_allocations == before.live_allocations);
  CHECK(after.in_use == before.in_use);
}

GPU_TEST_CASE("memory allocator gives oversized resources their own block", "[gpu][memory]") {
  auto& mem = test::context().memory();
  const auto before = mem.stats();
  gpu::Buffer big(test::context(), mem.blockSize() + 4096, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::DeviceLocal);
  CHECK(mem.stats().blocks == before.blocks + 1);
  CHECK(big.allocation().offset == 0);
}

TEST_CASE("device ranking prefers discrete, then integrated, then CPU, and honours overrides", "[gpu]") {
  auto candidate = [](std::uint32_t index, const char* name, VkPhysicalDeviceType type, const char* unsuitable = "") {
    gpu::DeviceCandidate c;
    c.index = index;
    c.name = name;
    c.type = type;
    c.unsuitable_reason = unsuitable;
    return c;
  };
  std::vector<gpu::DeviceCandidate> list = {
      candidate(0, "llvmpipe (LLVM 15)", VK_PHYSICAL_DEVICE_TYPE_CPU),
      candidate(1, "Intel UHD 770", VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU),
      candidate(2, "NVIDIA RTX", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU),
      candidate(3, "Old GPU", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, "needs Vulkan 1.3"),
  };
  CHECK(gpu::chooseDevice(list, "") == 2);
  CHECK(gpu::chooseDevice(list, "llvmpipe") == 0);
  CHECK(gpu::chooseDevice(list, "intel") == 1);
  CHECK(gpu::chooseDevice(list, "0") == 0);
  CHECK_THROWS_AS(gpu::chooseDevice(list, "old"), InputError);
  CHECK_THROWS_WITH(gpu::chooseDevice(list, "radeon"), Catch::Contains("no Vulkan device matches 'radeon'"));
  list.erase(list.begin(), list.begin() + 3);
  CHECK_THROWS_WITH(gpu::chooseDevice(list, ""), Catch::Contains("no suitable Vulkan device"));
}

GPU_TEST_CASE("graphics pass renders with depth test through the frame graph", "[gpu][graph]") {
  constexpr std::uint32_t kSize = 64;
  gpu::GraphicsPipelineDesc desc;
  desc.vertex_spirv = test::testShader("triangle_vert");
  desc.fragment_spirv = test::testShader("triangle_frag");
  desc.layout.push_constant_bytes = 20;
  desc.color_formats = {VK_FORMAT_R8G8B8A8_UNORM};
  desc.depth_format = VK_FORMAT_D32_SFLOAT;
  gpu::GraphicsPipeline pipeline(test::context(), "triangle", desc);
  gpu::Buffer host(test::context(), kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryUsage::HostReadback);

  graph::FrameGraph g(test::context(), 1);
  const auto result = g.importBuffer("pixels", {&host}, {true, VK_IMAGE_LAYOUT_GENERAL});
  struct Target {
    graph::ImageHandle colour, depth;
  };
  const Target& target = g.addPass<Target>(
      "draw", graph::PassKind::Graphics,
      [&](graph::PassBuilder& b, Target& d) {
        d.colour = b.write(b.createImage("colour", {kSize, kSize, VK_FORMAT_R8G8B8A8_UNORM}), graph::Access::ColorAttachment);
        d.depth = b.write(b.createImage("depth", {kSize, kSize, VK_FORMAT_D32_SFLOAT}), graph::Access::DepthAttachment);
      },
      [&](const Target& d, graph::PassContext& ctx) {
        VkRenderingAttachmentInfo colour{};
        colour.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO;
        colour.imageView = ctx.view(d.colour);
        colour.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        colour.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        colour.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        colour.clearValue.color = {{0, 0, 0, 1}};
        VkRenderingAttachmentInfo depth = colour;
        depth.imageView = ctx.view(d.depth);
        depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
        depth.clearValue.depthStencil = {1.0f, 0};
        VkRenderingInfo info{};
        info.sType = VK_STRUCTURE_TYPE_RENDERING_INFO;
        info.renderArea = {{0, 0}, {kSize, kSize}};
        info.layerCount = 1;
        info.colorAttachmentCount = 1;
        info.pColorAttachments = &colour;
        info.pDepthAttachment = &depth;
        VkCommandBuffer cmd = ctx.cmd();
        vkCmdBeginRendering(cmd, &info);
        const VkViewport viewport{0, 0, float(kSize), float(kSize), 0, 1};
        const VkRect2D scissor{{0, 0}, {kSize, kSize}};
        vkCmdSetViewport(cmd, 0, 1, &viewport);
        vkCmdSetScissor(cmd, 0, 1, &scissor);
        pipeline.bind(cmd);
        struct Push {
          float colour[4];
          float depth;
        };
        const Push near{{1, 0, 0, 1}, 0.25f}, far{{0, 1, 0, 1}, 0.75f};
        pipeline.pushConstants(cmd, near);  // drawn first, nearer: must survive the far one
        vkCmdDraw(cmd, 3, 1, 0, 0);
        pipeline.pushConstants(cmd, far);
        vkCmdDraw(cmd, 3, 1, 0, 0);
        vkCmdEndRendering(cmd);
      });
  const graph::ImageHandle colour = target.colour;
  struct Copy {
    graph::BufferHandle out;
  };
  g.addPass<Copy>(
      "readback", graph::PassKind::Transfer,
      [&](graph::PassBuilder& b, Copy& d) {
        b.read(colour, graph::Access::TransferRead);
        d.out = b.write(result, graph::Access::TransferWrite);
      },
      [&, colour](const Copy& d, graph::PassContext& ctx) {
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {kSize, kSize, 1};
        vkCmdCopyImageToBuffer(ctx.cmd(), ctx.image(colour), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, ctx.buffer(d.out), 1,
                               &region);
      });
  g.compile();
  g.beginFrame();
  g.execute();
  g.wait();
  auto pixel = [&](std::uint32_t x, std::uint32_t y) {
    std::uint32_t v = 0;
    std::memcpy(&v, host.mapped() + (y * kSize + x) * 4, 4);
    return v;
  };
  CHECK(pixel(32, 32) == 0xFF0000FFu);  // red (RGBA bytes 255,0,0,255), the nearer triangle
  CHECK(pixel(2, 2) == 0xFF000000u);    // cleared background
  // Only the draw pass uses the depth attachment, so its lifetime is that single step.
  CHECK(g.plan().resources[target.depth.index].first == g.plan().resources[target.depth.index].last);
}

GPU_TEST_CASE("images upload, read back, and are sampled through the frame graph", "[gpu][graph]") {
  constexpr std::uint32_t kW = 37, kH = 21;  // odd sizes on purpose
  std::vector<std::uint8_t> texels(kW * kH);
  for (std::size_t i = 0; i < texels.size(); ++i) texels[i] = static_cast<std::uint8_t>((i * 37 + 11) % 251);
  gpu::Image image(test::context(), {kW, kH, VK_FORMAT_R8_UNORM,
                                     VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                                         VK_IMAGE_USAGE_TRANSFER_SRC_BIT});
  gpu::uploadImage(test::context(), image, texels, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  CHECK(gpu::readbackImage(test::context(), image, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, 1) == texels);

  gpu::Sampler sampler(test::context(), VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
  gpu::PipelineLayoutDesc layout{{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 8};
  gpu::ComputePipeline pipeline(test::context(), "sample_image", test::testShader("sample_image_comp"), layout);
  gpu::Buffer host(test::context(), kW * kH * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUsage::HostReadback);

  graph::FrameGraph g(test::context(), 1);
  graph::ImportOptions image_options;
  image_options.steady_layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  const graph::ImageHandle input = g.importImage("texels", {&image}, image_options);
  graph::ImportOptions host_options;
  host_options.host_reads_after_frame = true;
  const graph::BufferHandle output = g.importBuffer("values", {&host}, host_options);
  struct Out {
    graph::BufferHandle values;
  };
  g.addPass<Out>(
      "sample", graph::PassKind::Compute,
      [&](graph::PassBuilder& b, Out& d) {
        b.read(input, graph::Access::SampledRead);
        d.values = b.write(output, graph::Access::StorageWrite);
      },
      [&, input](const Out& d, graph::PassContext& ctx) {
        VkDescriptorSet set = ctx.descriptors().allocate(pipeline.setLayout());
        gpu::DescriptorWriter()
            .image(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, ctx.view(input), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                   sampler.handle())
            .buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ctx.buffer(d.values))
            .update(ctx.device(), set);
        pipeline.bind(ctx.cmd());
        pipeline.bindSet(ctx.cmd(), set);
        const std::int32_t push[2] = {static_cast<std::int32_t>(kW), static_cast<std::int32_t>(kH)};
        pipeline.pushConstants(ctx.cmd(), push, sizeof(push));
        vkCmdDispatch(ctx.cmd(), (kW + 7) / 8, (kH + 7) / 8, 1);
      });
  g.compile();
  // The imported image is already in its steady layout and nothing writes it: no
  // barrier for it (the written import still waits for the previous frame's use).
  for (const auto& b : g.plan().steps[0].barriers) CHECK(b.resource != input.index);
  CHECK(g.plan().final_barriers.size() == 1);  // the host read of `values`
  g.beginFrame();
  g.execute();
  g.wait();
  std::vector<std::uint32_t> values(kW * kH);
  std::memcpy(values.data(), host.mapped(), values.size() * 4);
  bool all = true;
  for (std::size_t i = 0; i < texels.size(); ++i) all &= values[i] == texels[i];
  CHECK(all);
}
