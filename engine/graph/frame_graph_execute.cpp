// Per-frame execution: recording, barriers, host passes, timing, teardown.
#include <chrono>

#include "engine/gpu/context.h"
#include "engine/gpu/vk_check.h"
#include "engine/graph/frame_graph.h"
#include "engine/graph/frame_graph_impl.h"

namespace sensable::graph {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void recordBarriers(VkCommandBuffer cmd, const std::vector<Barrier>& barriers, const FrameSlot& slot,
                    const std::vector<ResourceNode>& resources) {
  if (barriers.empty()) return;
  std::vector<VkBufferMemoryBarrier2> buffer_barriers;
  std::vector<VkImageMemoryBarrier2> image_barriers;
  for (const Barrier& b : barriers) {
    if (b.image) {
      VkImageMemoryBarrier2 ib{};
      ib.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2;
      ib.srcStageMask = b.src_stages;
      ib.srcAccessMask = b.src_access;
      ib.dstStageMask = b.dst_stages;
      ib.dstAccessMask = b.dst_access;
      ib.oldLayout = b.old_layout;
      ib.newLayout = b.new_layout;
      ib.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      ib.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      ib.image = slot.images[b.resource];
      ib.subresourceRange = {gpu::aspectOf(resources[b.resource].image.format), 0, VK_REMAINING_MIP_LEVELS, 0, 1};
      image_barriers.push_back(ib);
    } else {
      VkBufferMemoryBarrier2 bb{};
      bb.sType = VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2;
      bb.srcStageMask = b.src_stages;
      bb.srcAccessMask = b.src_access;
      bb.dstStageMask = b.dst_stages;
      bb.dstAccessMask = b.dst_access;
      bb.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      bb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      bb.buffer = slot.buffers[b.resource];
      bb.size = VK_WHOLE_SIZE;
      buffer_barriers.push_back(bb);
    }
  }
  VkDependencyInfo dep{};
  dep.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO;
  dep.bufferMemoryBarrierCount = static_cast<std::uint32_t>(buffer_barriers.size());
  dep.pBufferMemoryBarriers = buffer_barriers.data();
  dep.imageMemoryBarrierCount = static_cast<std::uint32_t>(image_barriers.size());
  dep.pImageMemoryBarriers = image_barriers.data();
  vkCmdPipelineBarrier2(cmd, &dep);
}

VkCommandBuffer beginCommands(VkDevice device, FrameSlot& slot, std::size_t segment) {
  while (slot.cmds.size() <= segment) {
    VkCommandBufferAllocateInfo alloc{};
    alloc.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    alloc.commandPool = slot.pool;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    SENSABLE_VK_CHECK(vkAllocateCommandBuffers(device, &alloc, &cmd));
    slot.cmds.push_back(cmd);
  }
  VkCommandBufferBeginInfo begin{};
  begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  SENSABLE_VK_CHECK(vkBeginCommandBuffer(slot.cmds[segment], &begin));
  return slot.cmds[segment];
}

void submit(VkQueue queue, VkCommandBuffer cmd, VkFence fence) {
  SENSABLE_VK_CHECK(vkEndCommandBuffer(cmd));
  VkSubmitInfo info{};
  info.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  info.commandBufferCount = 1;
  info.pCommandBuffers = &cmd;
  SENSABLE_VK_CHECK(vkQueueSubmit(queue, 1, &info, fence));
}

}  // namespace

void FrameGraph::createFrameResources() {
  VkDevice device = context_.device();
  const auto queries = static_cast<std::uint32_t>(2 * plan_.steps.size());
  for (auto& slot : impl_->slots) {
    slot.descriptors = std::make_unique<gpu::DescriptorAllocator>(context_);
    slot.timestamps = std::make_unique<gpu::TimestampPool>(context_, queries);
    VkCommandPoolCreateInfo pool{};
    pool.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    pool.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    pool.queueFamilyIndex = context_.queueFamily();
    SENSABLE_VK_CHECK(vkCreateCommandPool(device, &pool, nullptr, &slot.pool));
    VkFenceCreateInfo fence{};
    fence.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    SENSABLE_VK_CHECK(vkCreateFence(device, &fence, nullptr, &slot.fence));
    slot.cpu_ms.assign(plan_.steps.size(), 0.0);
  }
}

FrameGraph::~FrameGraph() {
  VkDevice device = context_.device();
  for (auto& slot : impl_->slots)
    if (slot.pending) vkWaitForFences(device, 1, &slot.fence, VK_TRUE, UINT64_MAX);
  for (auto& slot : impl_->slots) {
    for (const auto& [key, view] : slot.texel_views) vkDestroyBufferView(device, view, nullptr);
    for (std::size_t r = 0; r < impl_->resources.size(); ++r) {
      if (impl_->resources[r].imported) continue;
      if (slot.views[r]) vkDestroyImageView(device, slot.views[r], nullptr);
      if (slot.images[r]) vkDestroyImage(device, slot.images[r], nullptr);
      if (slot.buffers[r]) vkDestroyBuffer(device, slot.buffers[r], nullptr);
    }
    for (const auto& mem : slot.memory) context_.memory().free(mem);
    if (slot.fence) vkDestroyFence(device, slot.fence, nullptr);
    if (slot.pool) vkDestroyCommandPool(device, slot.pool, nullptr);
  }
}

void FrameGraph::collect(std::uint32_t index) {
  FrameSlot& slot = impl_->slots[index];
  if (!slot.pending) return;
  try {
    const gpu::GpuWork work("waiting for the frame graph's passes", firstPassName(), lastPassName());
    SENSABLE_VK_CHECK(vkWaitForFences(context_.device(), 1, &slot.fence, VK_TRUE, UINT64_MAX));
    SENSABLE_VK_CHECK(vkResetFences(context_.device(), 1, &slot.fence));
  } catch (...) {
    slot.pending = false;  // a lost device signals nothing more
    context_.rethrowNotingLoss();
  }
  slot.pending = false;
  FrameTimings t;
  t.wall_ms = msSince(slot.submitted);
  double first = 0, last = 0;
  bool any = false;
  for (std::size_t s = 0; s < plan_.steps.size(); ++s) {
    const PassNode& pass = impl_->passes[plan_.steps[s].pass];
    PassTiming pt{pass.name, 0.0, slot.cpu_ms[s]};
    // Host passes write no timestamps; their queries stay unavailable.
    const auto ns = pass.kind == PassKind::Host || !slot.timed ? std::vector<double>{}
                                                : slot.timestamps->readNanoseconds(static_cast<std::uint32_t>(2 * s), 2);
    if (!ns.empty()) {
      pt.gpu_ms = (ns[1] - ns[0]) * 1e-6;
      if (!any) first = ns[0];
      last = ns[1];
      any = true;
    }
    t.passes.push_back(std::move(pt));
  }
  t.gpu_total_ms = any ? (last - first) * 1e-6 : 0.0;
  last_timings_ = std::move(t);
}

std::uint32_t FrameGraph::beginFrame() {
  if (!compiled_) throw Error("frame graph: beginFrame() before compile()");
  context_.requireNotLost("FrameGraph::beginFrame");
  if (impl_->current_slot >= 0) throw Error("frame graph: beginFrame() called twice without execute()");
  const std::uint32_t index = impl_->next_slot;
  collect(index);
  FrameSlot& slot = impl_->slots[index];
  slot.descriptors->reset();
  SENSABLE_VK_CHECK(vkResetCommandPool(context_.device(), slot.pool, 0));
  impl_->current_slot = index;
  return index;
}

void FrameGraph::execute() {
  if (impl_->current_slot < 0) throw Error("frame graph: execute() without beginFrame()");
  try {
    record();
  } catch (...) {
    impl_->current_slot = -1;  // the frame is dropped; beginFrame() may start another
    context_.rethrowNotingLoss();
  }
}

std::string_view FrameGraph::firstPassName() const {
  return plan_.steps.empty() ? std::string_view{} : std::string_view(impl_->passes[plan_.steps.front().pass].name);
}

std::string_view FrameGraph::lastPassName() const {
  return plan_.steps.empty() ? std::string_view{} : std::string_view(impl_->passes[plan_.steps.back().pass].name);
}

void FrameGraph::record() {
  context_.requireNotLost("FrameGraph::execute");
  const auto index = static_cast<std::uint32_t>(impl_->current_slot);
  FrameSlot& slot = impl_->slots[index];
  VkDevice device = context_.device();
  std::size_t segment = 0;
  VkCommandBuffer cmd = beginCommands(device, slot, segment);
  slot.timed = gpu_timestamps_;
  if (slot.timed) slot.timestamps->reset(cmd, static_cast<std::uint32_t>(2 * plan_.steps.size()));
  slot.submitted = Clock::now();
  std::string_view segment_first = firstPassName();  // the first pass of the commands being recorded
  for (std::uint32_t s = 0; s < plan_.steps.size(); ++s) {
    const PlannedPass& step = plan_.steps[s];
    PassNode& pass = impl_->passes[step.pass];
    recordBarriers(cmd, step.barriers, slot, impl_->resources);
    if (pass.kind == PassKind::Host) {
      // Run everything recorded so far, then the callback on the CPU, then go on.
      {
        const gpu::GpuWork work("the frame graph's passes", segment_first, pass.name);
        submit(context_.queue(), cmd, slot.fence);
        SENSABLE_VK_CHECK(vkWaitForFences(device, 1, &slot.fence, VK_TRUE, UINT64_MAX));
        SENSABLE_VK_CHECK(vkResetFences(device, 1, &slot.fence));
      }
      const auto t0 = Clock::now();
      PassContext ctx(*this, step.pass, index, VK_NULL_HANDLE);
      pass.execute(ctx);
      slot.cpu_ms[s] = msSince(t0);
      cmd = beginCommands(device, slot, ++segment);
      segment_first = s + 1 < plan_.steps.size() ? std::string_view(impl_->passes[plan_.steps[s + 1].pass].name) : std::string_view{};
      continue;
    }
    if (slot.timed) slot.timestamps->write(cmd, 2 * s, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT);
    const auto t0 = Clock::now();
    PassContext ctx(*this, step.pass, index, cmd);
    const gpu::GpuWork work("recording the frame graph's pass", pass.name);
    pass.execute(ctx);
    slot.cpu_ms[s] = msSince(t0);
    if (slot.timed) slot.timestamps->write(cmd, 2 * s + 1, VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT);
  }
  recordBarriers(cmd, plan_.final_barriers, slot, impl_->resources);
  {
    const gpu::GpuWork work("the frame graph's passes", segment_first, lastPassName());
    submit(context_.queue(), cmd, slot.fence);
  }
  slot.pending = true;
  impl_->last_submitted = index;
  impl_->current_slot = -1;
  impl_->next_slot = (index + 1) % frames_in_flight_;
}

void FrameGraph::wait() {
  if (impl_->last_submitted >= 0) collect(static_cast<std::uint32_t>(impl_->last_submitted));
}

void FrameGraph::waitAll() {
  // Oldest first, so timings() ends with the most recent frame.
  for (std::uint32_t i = 0; i < frames_in_flight_; ++i) collect((impl_->next_slot + i) % frames_in_flight_);
}

VkDevice PassContext::device() const { return graph_.context_.device(); }

VkBuffer PassContext::buffer(BufferHandle h) const { return graph_.impl_->slots[slot_].buffers.at(h.index); }

VkDeviceSize PassContext::bufferSize(BufferHandle h) const { return graph_.impl_->resources.at(h.index).buffer.size; }

std::uint8_t* PassContext::mapped(BufferHandle h) const {
  const ResourceNode& r = graph_.impl_->resources.at(h.index);
  if (!r.imported) throw Error("frame graph: '" + r.name + "' is transient and has no host mapping");
  gpu::Buffer* b = r.imported_buffers[r.imported_buffers.size() == 1 ? 0 : slot_];
  if (!b->mapped()) throw Error("frame graph: '" + r.name + "' is not host visible");
  return b->mapped();
}

VkImage PassContext::image(ImageHandle h) const { return graph_.impl_->slots[slot_].images.at(h.index); }

VkImageView PassContext::view(ImageHandle h) const { return graph_.impl_->slots[slot_].views.at(h.index); }

VkBufferView PassContext::texelView(BufferHandle h, VkFormat format) const {
  FrameSlot& slot = graph_.impl_->slots[slot_];
  VkBufferView& view = slot.texel_views[{h.index, format}];
  if (!view) {
    const ResourceNode& node = graph_.impl_->resources.at(h.index);
    view = gpu::createBufferView(graph_.context_, slot.buffers.at(h.index), node.buffer.size, format);
  }
  return view;
}

gpu::DescriptorAllocator& PassContext::descriptors() const { return *graph_.impl_->slots[slot_].descriptors; }

void PassContext::barrierBetweenCommands() const {
  const PassNode& pass = graph_.impl_->passes[pass_];
  VkMemoryBarrier2 b{};
  b.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER_2;
  for (const auto& a : pass.accesses) {
    const AccessScope s = scopeOf(pass.kind, a.access);
    b.dstStageMask |= s.stages;
    b.dstAccessMask |= s.access;
    if (accessWrites(a.access)) {
      b.srcStageMask |= s.stages;
      b.srcAccessMask |= s.access;
    }
  }
  if (!b.srcStageMask) return;
  VkDependencyInfo dep{};
  dep.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO;
  dep.memoryBarrierCount = 1;
  dep.pMemoryBarriers = &b;
  vkCmdPipelineBarrier2(cmd_, &dep);
}

}  // namespace sensable::graph
