// Frame-graph unit tests: ordering, culling, barrier placement (including aliased
// memory), lifetimes, and real execution over several frames in flight.
#include <cstring>

#include "engine/gpu/descriptors.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "engine/graph/frame_graph.h"
#include "tests/support/gpu_test.h"

using namespace sensable;
using graph::Access;
using graph::BufferHandle;
using graph::FrameGraph;
using graph::PassBuilder;
using graph::PassContext;
using graph::PassKind;

namespace {

struct Out {
  BufferHandle out;
};
struct Nothing {};

void noop(const Out&, PassContext&) {}

// Index in plan order of the pass named `name`, or -1.
int stepOf(const FrameGraph& g, const std::string& name) {
  for (std::size_t s = 0; s < g.plan().steps.size(); ++s)
    if (g.passName(g.plan().steps[s].pass) == name) return static_cast<int>(s);
  return -1;
}

const graph::Barrier* barrierFor(const FrameGraph& g, const std::string& pass, BufferHandle h) {
  const int s = stepOf(g, pass);
  if (s < 0) return nullptr;
  for (const auto& b : g.plan().steps[static_cast<std::size_t>(s)].barriers)
    if (b.resource == h.index) return &b;
  return nullptr;
}

}  // namespace

GPU_TEST_CASE("frame graph orders passes by their data dependencies", "[graph]") {
  gpu::Buffer host(test::context(), 256, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryUsage::HostReadback);
  FrameGraph g(test::context(), 1);
  const BufferHandle imported = g.importBuffer("result", {&host});
  BufferHandle a = g.addPass<Out>("make_a", PassKind::Compute,
                                  [&](PassBuilder& b, Out& d) { d.out = b.write(b.createBuffer("a", {256}), Access::StorageWrite); },
                                  noop).out;
  BufferHandle c = g.addPass<Out>("make_c", PassKind::Compute,
                                  [&](PassBuilder& b, Out& d) { d.out = b.write(b.createBuffer("c", {256}), Access::StorageWrite); },
                                  noop).out;
  BufferHandle ab = g.addPass<Out>("a_to_b", PassKind::Compute,
                                   [&](PassBuilder& b, Out& d) {
                                     b.read(a, Access::StorageRead);
                                     b.read(c, Access::StorageRead);
                                     d.out = b.write(b.createBuffer("b", {256}), Access::StorageWrite);
                                   },
                                   noop).out;
  // Writes `a` again: must come after a_to_b read the old version (write-after-read).
  g.addPass<Out>("rewrite_a", PassKind::Compute,
                 [&](PassBuilder& b, Out& d) {
                   d.out = b.write(a, Access::StorageWrite);
                   b.sideEffect();
                 },
                 noop);
  g.addPass<Out>("copy_out", PassKind::Transfer,
                 [&](PassBuilder& b, Out& d) {
                   b.read(ab, Access::TransferRead);
                   d.out = b.write(imported, Access::TransferWrite);
                 },
                 noop);
  g.compile();
  REQUIRE(g.plan().steps.size() == 5);
  CHECK(stepOf(g, "make_a") < stepOf(g, "a_to_b"));
  CHECK(stepOf(g, "make_c") < stepOf(g, "a_to_b"));
  CHECK(stepOf(g, "a_to_b") < stepOf(g, "rewrite_a"));
  CHECK(stepOf(g, "a_to_b") < stepOf(g, "copy_out"));
}

GPU_TEST_CASE("frame graph culls passes whose outputs nothing consumes", "[graph]") {
  gpu::Buffer host(test::context(), 256, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryUsage::HostReadback);
  FrameGraph g(test::context(), 1);
  const BufferHandle imported = g.importBuffer("result", {&host});
  BufferHandle used = g.addPass<Out>("producer", PassKind::Compute,
                                     [&](PassBuilder& b, Out& d) { d.out = b.write(b.createBuffer("used", {256}), Access::StorageWrite); },
                                     noop).out;
  BufferHandle unused = g.addPass<Out>("dead_end", PassKind::Compute,
                                       [&](PassBuilder& b, Out& d) {
                                         b.read(used, Access::StorageRead);
                                         d.out = b.write(b.createBuffer("unused", {256}), Access::StorageWrite);
                                       },
                                       noop).out;
  g.addPass<Out>("dead_consumer", PassKind::Compute,
                 [&](PassBuilder& b, Out& d) {
                   b.read(unused, Access::StorageRead);
                   d.out = b.write(b.createBuffer("unused2", {256}), Access::StorageWrite);
                 },
                 noop);
  g.addPass<Out>("logger", PassKind::Compute, [&](PassBuilder& b, Out&) { b.read(used, Access::StorageRead); b.sideEffect(); },
                 noop);
  g.addPass<Out>("copy_out", PassKind::Transfer,
                 [&](PassBuilder& b, Out& d) {
                   b.read(used, Access::TransferRead);
                   d.out = b.write(imported, Access::TransferWrite);
                 },
                 noop);
  g.compile();
  const auto& plan = g.plan();
  CHECK(plan.steps.size() == 3);
  CHECK(stepOf(g, "dead_end") == -1);
  CHECK(stepOf(g, "dead_consumer") == -1);
  CHECK(stepOf(g, "logger") >= 0);
  CHECK(plan.resources[unused.index].used == false);  // a culled pass's outputs get no memory
  CHECK(g.dot().find("dead_end") != std::string::npos);
}

GPU_TEST_CASE("frame graph derives barriers and image layouts from declared accesses", "[graph]") {
  gpu::Buffer host(test::context(), 4096, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryUsage::HostReadback);
  FrameGraph g(test::context(), 1);
  const BufferHandle imported = g.importBuffer("result", {&host}, {true, VK_IMAGE_LAYOUT_GENERAL});
  BufferHandle x = g.addPass<Out>("write_x", PassKind::Compute,
                                  [&](PassBuilder& b, Out& d) { d.out = b.write(b.createBuffer("x", {4096}), Access::StorageWrite); },
                                  noop).out;
  g.addPass<Nothing>("read_x", PassKind::Compute, [&](PassBuilder& b, Nothing&) { b.read(x, Access::StorageRead); b.sideEffect(); },
                     [](const Nothing&, PassContext&) {});
  g.addPass<Nothing>("read_x_again", PassKind::Compute,
                     [&](PassBuilder& b, Nothing&) { b.read(x, Access::StorageRead); b.sideEffect(); },
                     [](const Nothing&, PassContext&) {});
  g.addPass<Out>("copy_x", PassKind::Transfer,
                 [&](PassBuilder& b, Out& d) {
                   b.read(x, Access::TransferRead);
                   d.out = b.write(imported, Access::TransferWrite);
                 },
                 noop);
  g.addPass<Out>("overwrite_x", PassKind::Compute,
                 [&](PassBuilder& b, Out& d) { d.out = b.write(x, Access::StorageWrite); b.sideEffect(); }, noop);
  struct Img {
    graph::ImageHandle image;
  };
  graph::ImageHandle img = g.addPass<Img>("write_image", PassKind::Compute,
                                          [&](PassBuilder& b, Img& d) {
                                            d.image = b.write(b.createImage("img", {64, 64, VK_FORMAT_R8G8B8A8_UNORM}),
                                                              Access::StorageWrite);
                                          },
                                          [](const Img&, PassContext&) {}).image;
  g.addPass<Img>("sample_image", PassKind::Compute, [&](PassBuilder& b, Img&) { b.read(img, Access::SampledRead); b.sideEffect(); },
                 [](const Img&, PassContext&) {});
  g.compile();

  CHECK(barrierFor(g, "write_x", x) == nullptr);  // first use of a transient buffer: nothing to wait for
  const graph::Barrier* raw = barrierFor(g, "read_x", x);
  REQUIRE(raw);
  CHECK(raw->src_stages == VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
  CHECK(raw->src_access == VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  CHECK(raw->dst_access == VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
  CHECK(barrierFor(g, "read_x_again", x) == nullptr);  // already visible to compute reads
  const graph::Barrier* to_transfer = barrierFor(g, "copy_x", x);
  REQUIRE(to_transfer);  // a new stage needs the write made visible again
  CHECK(to_transfer->dst_stages == VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT);
  const graph::Barrier* war = barrierFor(g, "overwrite_x", x);
  REQUIRE(war);  // write-after-read: waits for the compute and transfer reads
  CHECK((war->src_stages & VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT) != 0);
  CHECK((war->src_stages & VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT) != 0);

  const int ws = stepOf(g, "write_image"), ss = stepOf(g, "sample_image");
  REQUIRE(g.plan().steps[static_cast<std::size_t>(ws)].barriers.size() == 1);
  const auto& first = g.plan().steps[static_cast<std::size_t>(ws)].barriers[0];
  CHECK(first.old_layout == VK_IMAGE_LAYOUT_UNDEFINED);
  CHECK(first.new_layout == VK_IMAGE_LAYOUT_GENERAL);
  REQUIRE(g.plan().steps[static_cast<std::size_t>(ss)].barriers.size() == 1);
  const auto& transition = g.plan().steps[static_cast<std::size_t>(ss)].barriers[0];
  CHECK(transition.old_layout == VK_IMAGE_LAYOUT_GENERAL);
  CHECK(transition.new_layout == VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  CHECK(transition.src_access == VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);

  // The host reads the import after the frame: a final barrier to the host stage.
  bool host_barrier = false;
  for (const auto& b : g.plan().final_barriers)
    host_barrier |= b.resource == imported.index && b.dst_stages == VK_PIPELINE_STAGE_2_HOST_BIT;
  CHECK(host_barrier);
}

GPU_TEST_CASE("frame graph aliases transient memory and orders reuse with barriers", "[graph]") {
  gpu::Buffer host(test::context(), 1 << 20, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryUsage::HostReadback);
  FrameGraph g(test::context(), 1);
  const BufferHandle imported = g.importBuffer("result", {&host});
  const VkDeviceSize size = 1 << 20;
  BufferHandle first = g.addPass<Out>("p1_write_first", PassKind::Compute,
                                      [&](PassBuilder& b, Out& d) { d.out = b.write(b.createBuffer("first", {size}), Access::StorageWrite); },
                                      noop).out;
  BufferHandle overlapping = g.addPass<Out>("p2_read_first", PassKind::Compute,
                                            [&](PassBuilder& b, Out& d) {
                                              b.read(first, Access::StorageRead);
                                              d.out = b.write(b.createBuffer("overlapping", {size}), Access::StorageWrite);
                                            },
                                            noop).out;
  BufferHandle second = g.addPass<Out>("p3_write_second", PassKind::Compute,
                                       [&](PassBuilder& b, Out& d) {
                                         b.read(overlapping, Access::StorageRead);
                                         d.out = b.write(b.createBuffer("second", {size}), Access::StorageWrite);
                                       },
                                       noop).out;
  g.addPass<Out>("p4_copy_second", PassKind::Transfer,
                 [&](PassBuilder& b, Out& d) {
                   b.read(second, Access::TransferRead);
                   d.out = b.write(imported, Access::TransferWrite);
                 },
                 noop);
  g.compile();
  const auto& plan = g.plan();
  const auto& rf = plan.resources[first.index];
  const auto& ro = plan.resources[overlapping.index];
  const auto& rs = plan.resources[second.index];
  // Lifetimes in plan steps.
  CHECK(rf.first == 0);
  CHECK(rf.last == 1);
  CHECK(ro.first == 1);
  CHECK(ro.last == 2);
  CHECK(rs.first == 2);
  CHECK(rs.last == 3);
  // `first` and `overlapping` live at once; `second` starts after `first` ends.
  REQUIRE(rf.memory_group == rs.memory_group);
  CHECK((ro.offset >= rf.offset + rf.size || rf.offset >= ro.offset + ro.size));
  CHECK(rs.offset == rf.offset);
  CHECK(rs.aliases == static_cast<std::int64_t>(first.index));
  CHECK(plan.group_bytes[rf.memory_group] < 3 * size);
  // Reuse waits for the last reader of the previous occupant (write-after-read through memory) ...
  const graph::Barrier* alias = barrierFor(g, "p3_write_second", second);
  REQUIRE(alias);
  CHECK(alias->aliasing);
  CHECK(alias->previous_resource == first.index);
  CHECK((alias->src_stages & VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT) != 0);
  // ... and the read of the new occupant waits for its write (read-after-write).
  const graph::Barrier* raw = barrierFor(g, "p4_copy_second", second);
  REQUIRE(raw);
  CHECK(raw->src_access == VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  CHECK(raw->dst_access == VK_ACCESS_2_TRANSFER_READ_BIT);
}

GPU_TEST_CASE("frame graph refuses stale handles and reads of unwritten resources", "[graph]") {
  FrameGraph g(test::context(), 1);
  BufferHandle v0;
  BufferHandle v1 = g.addPass<Out>("w", PassKind::Compute,
                                   [&](PassBuilder& b, Out& d) {
                                     v0 = b.createBuffer("x", {64});
                                     d.out = b.write(v0, Access::StorageWrite);
                                   },
                                   noop).out;
  CHECK(v1.version == v0.version + 1);
  CHECK_THROWS_WITH(g.addPass<Out>("stale", PassKind::Compute, [&](PassBuilder& b, Out&) { b.read(v0, Access::StorageRead); }, noop),
                    Catch::Contains("stale"));
  CHECK_THROWS_WITH(g.addPass<Out>("unwritten", PassKind::Compute,
                                   [&](PassBuilder& b, Out&) { b.read(b.createBuffer("y", {64}), Access::StorageRead); }, noop),
                    Catch::Contains("before any pass writes it"));
}

namespace {

struct Pipelines {
  gpu::ComputePipeline fill{test::context(), "fill_index", test::testShader("fill_index_comp"),
                            {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 8}};
  gpu::ComputePipeline add{test::context(), "add_value", test::testShader("add_value_comp"),
                           {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 8}};
};

void run(const PassContext& ctx, const gpu::ComputePipeline& pipe, std::initializer_list<VkBuffer> buffers,
         std::uint32_t count, std::uint32_t value) {
  pipe.bind(ctx.cmd());
  pipe.bindSet(ctx.cmd(), gpu::storageBufferSet(ctx.device(), ctx.descriptors(), pipe.setLayout(), buffers));
  const std::uint32_t push[2] = {count, value};
  pipe.pushConstants(ctx.cmd(), push, sizeof(push));
  vkCmdDispatch(ctx.cmd(), (count + 63) / 64, 1, 1);
}

}  // namespace

GPU_TEST_CASE("frame graph executes with aliased memory, host passes and frames in flight", "[graph]") {
  constexpr std::uint32_t kCount = 4096;
  constexpr VkDeviceSize kBytes = kCount * 4;
  Pipelines pipes;
  std::vector<gpu::Buffer> results;
  for (int i = 0; i < 2; ++i)
    results.emplace_back(test::context(), kBytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                         gpu::MemoryUsage::HostReadback);
  FrameGraph g(test::context(), 2);
  const BufferHandle result = g.importBuffer("result", {&results[0], &results[1]}, {true, VK_IMAGE_LAYOUT_GENERAL});
  std::uint32_t frame_value = 0;
  std::uint32_t host_seen = 0;

  BufferHandle a = g.addPass<Out>(
                        "fill_a", PassKind::Compute,
                        [&](PassBuilder& b, Out& d) { d.out = b.write(b.createBuffer("a", {kBytes}), Access::StorageWrite); },
                        [&](const Out& d, PassContext& ctx) { run(ctx, pipes.fill, {ctx.buffer(d.out)}, kCount, frame_value); })
                       .out;
  BufferHandle b1 = g.addPass<Out>(
                         "a_plus_1", PassKind::Compute,
                         [&](PassBuilder& b, Out& d) {
                           b.read(a, Access::StorageRead);
                           d.out = b.write(b.createBuffer("b", {kBytes}), Access::StorageWrite);
                         },
                         [&, a](const Out& d, PassContext& ctx) { run(ctx, pipes.add, {ctx.buffer(a), ctx.buffer(d.out)}, kCount, 1); })
                        .out;
  // `c` can take the memory of `a`, whose last reader ran before.
  BufferHandle c = g.addPass<Out>(
                        "b_plus_10", PassKind::Compute,
                        [&](PassBuilder& b, Out& d) {
                          b.read(b1, Access::StorageRead);
                          d.out = b.write(b.createBuffer("c", {kBytes}), Access::StorageWrite);
                        },
                        [&, b1](const Out& d, PassContext& ctx) { run(ctx, pipes.add, {ctx.buffer(b1), ctx.buffer(d.out)}, kCount, 10); })
                       .out;
  BufferHandle copied = g.addPass<Out>(
                             "copy_out", PassKind::Transfer,
                             [&](PassBuilder& b, Out& d) {
                               b.read(c, Access::TransferRead);
                               d.out = b.write(result, Access::TransferWrite);
                             },
                             [&, c](const Out& d, PassContext& ctx) {
                               const VkBufferCopy region{0, 0, kBytes};
                               vkCmdCopyBuffer(ctx.cmd(), ctx.buffer(c), ctx.buffer(d.out), 1, &region);
                             })
                            .out;
  g.addPass<Nothing>(
      "host_check", PassKind::Host,
      [&](PassBuilder& b, Nothing&) {
        b.read(copied, Access::HostRead);
        b.sideEffect();
      },
      [&, copied](const Nothing&, PassContext& ctx) {
        std::uint32_t first = 0;
        std::memcpy(&first, ctx.mapped(copied), 4);
        host_seen = first;
      });
  g.compile();
  CHECK(g.plan().resources[c.index].offset == g.plan().resources[a.index].offset);

  for (std::uint32_t frame = 0; frame < 5; ++frame) {
    frame_value = 1000 * frame;
    const std::uint32_t slot = g.beginFrame();
    CHECK(slot == frame % 2);
    g.execute();
    g.wait();
    CHECK(host_seen == frame_value + 11);
    std::vector<std::uint32_t> out(kCount);
    std::memcpy(out.data(), results[slot].mapped(), kBytes);
    bool all = true;
    for (std::uint32_t i = 0; i < kCount; ++i) all &= out[i] == frame_value + i + 11;
    CHECK(all);
  }
  const auto& t = g.timings();
  REQUIRE(t.passes.size() == 5);
  CHECK(t.passes[0].name == "fill_a");
  CHECK(t.wall_ms > 0);
  CHECK(t.passes[0].gpu_ms > 0);
  CHECK(g.dot().find("aliases") != std::string::npos);

  // Without timestamps the frames still run and are timed on the CPU side only; the
  // slot of each frame remembers whether it wrote timestamps.
  for (const bool timestamps : {false, false, true}) {
    g.setGpuTimestamps(timestamps);
    frame_value = 77;
    g.beginFrame();
    g.execute();
    g.wait();
    CHECK(host_seen == 77 + 11);
    INFO("timestamps " << timestamps);
    CHECK(g.timings().wall_ms > 0);
    for (const auto& p : g.timings().passes) {
      if (!timestamps) CHECK(p.gpu_ms == 0);
      else if (p.name == "fill_a") CHECK(p.gpu_ms > 0);
    }
  }
}

GPU_TEST_CASE("frame graph keeps several frames in flight without mixing their resources", "[graph]") {
  constexpr std::uint32_t kCount = 1 << 16;
  constexpr VkDeviceSize kBytes = kCount * 4;
  Pipelines pipes;
  std::vector<gpu::Buffer> results;
  for (int i = 0; i < 3; ++i)
    results.emplace_back(test::context(), kBytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryUsage::HostReadback);
  FrameGraph g(test::context(), 3);
  const BufferHandle result =
      g.importBuffer("result", {&results[0], &results[1], &results[2]}, {true, VK_IMAGE_LAYOUT_GENERAL});
  std::uint32_t frame_value = 0;
  BufferHandle a = g.addPass<Out>(
                        "fill", PassKind::Compute,
                        [&](PassBuilder& b, Out& d) { d.out = b.write(b.createBuffer("a", {kBytes}), Access::StorageWrite); },
                        [&](const Out& d, PassContext& ctx) { run(ctx, pipes.fill, {ctx.buffer(d.out)}, kCount, frame_value); })
                       .out;
  g.addPass<Out>(
      "copy_out", PassKind::Transfer,
      [&](PassBuilder& b, Out& d) {
        b.read(a, Access::TransferRead);
        d.out = b.write(result, Access::TransferWrite);
      },
      [&, a](const Out& d, PassContext& ctx) {
        const VkBufferCopy region{0, 0, kBytes};
        vkCmdCopyBuffer(ctx.cmd(), ctx.buffer(a), ctx.buffer(d.out), 1, &region);
      });
  g.compile();
  // Three frames submitted back to back, each with its own transient memory.
  for (std::uint32_t frame = 0; frame < 3; ++frame) {
    frame_value = 100000 * (frame + 1);
    CHECK(g.beginFrame() == frame);
    g.execute();
  }
  g.waitAll();
  for (std::uint32_t slot = 0; slot < 3; ++slot) {
    std::vector<std::uint32_t> out(kCount);
    std::memcpy(out.data(), results[slot].mapped(), kBytes);
    bool all = true;
    for (std::uint32_t i = 0; i < kCount; ++i) all &= out[i] == 100000 * (slot + 1) + i;
    CHECK(all);
  }
}
