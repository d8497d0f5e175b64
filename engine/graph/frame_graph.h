#pragma once
// The frame graph: passes declare the virtual resources they read and write in a setup
// step and record commands in an execute step. compile() orders the passes, culls
// those whose results nothing consumes, derives every barrier and image layout
// transition, computes resource lifetimes and aliases the memory of transient
// resources whose lifetimes do not overlap. A compiled graph is executed every frame
// without being rebuilt, with several frames in flight. It knows nothing of vision.
#include <vulkan/vulkan.h>

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/graph/blackboard.h"
#include "engine/graph/plan.h"
#include "engine/graph/resource.h"

namespace sensable::gpu {
class Context;
class Buffer;
class Image;
class DescriptorAllocator;
}  // namespace sensable::gpu

namespace sensable::graph {

class FrameGraph;

// Declares one pass's resource use; handed to the setup callback.
class PassBuilder {
 public:
  BufferHandle createBuffer(const std::string& name, const BufferDesc& desc);
  ImageHandle createImage(const std::string& name, const ImageDesc& desc);
  // Reads keep the handle's version; writes return the next version, and the handle
  // passed in becomes stale.
  BufferHandle read(BufferHandle handle, Access access);
  ImageHandle read(ImageHandle handle, Access access);
  BufferHandle write(BufferHandle handle, Access access);
  ImageHandle write(ImageHandle handle, Access access);
  // Keeps the pass even when nothing consumes its outputs.
  void sideEffect();

 private:
  friend class FrameGraph;
  PassBuilder(FrameGraph& graph, std::uint32_t pass) : graph_(graph), pass_(pass) {}
  FrameGraph& graph_;
  std::uint32_t pass_;
};

// What an execute callback sees: the command buffer and the physical resources of
// the frame slot being recorded.
class PassContext {
 public:
  VkCommandBuffer cmd() const { return cmd_; }
  std::uint32_t slot() const { return slot_; }
  VkDevice device() const;
  VkBuffer buffer(BufferHandle handle) const;
  VkDeviceSize bufferSize(BufferHandle handle) const;
  std::uint8_t* mapped(BufferHandle handle) const;  // host passes: host-visible imports only
  VkImage image(ImageHandle handle) const;
  VkImageView view(ImageHandle handle) const;
  // A texel-buffer view of the whole buffer as `format` (see gpu::createBufferView),
  // made on first use and kept with the frame slot. Declare the access as SampledRead
  // (uniform texel buffer) or a Storage access (storage texel buffer).
  VkBufferView texelView(BufferHandle handle, VkFormat format) const;
  gpu::DescriptorAllocator& descriptors() const;
  // Orders successive dispatches or draws inside this pass that touch the resources it
  // writes (in-place iterations): a barrier over this pass's own write scope.
  void barrierBetweenCommands() const;

 private:
  friend class FrameGraph;
  PassContext(const FrameGraph& graph, std::uint32_t pass, std::uint32_t slot, VkCommandBuffer cmd)
      : graph_(graph), pass_(pass), slot_(slot), cmd_(cmd) {}
  const FrameGraph& graph_;
  std::uint32_t pass_;
  std::uint32_t slot_;
  VkCommandBuffer cmd_;
};

struct ImportOptions {
  // The host reads the buffer after the frame completes (readback targets).
  bool host_reads_after_frame = false;
  // Images: the layout the image is in between frames; the graph returns it there.
  VkImageLayout steady_layout = VK_IMAGE_LAYOUT_GENERAL;
};

struct PassTiming {
  std::string name;
  double gpu_ms = 0;  // from timestamps; 0 for host passes or without timestamp support
  double cpu_ms = 0;  // recording (or, for host passes, running) the execute callback
};

struct FrameTimings {
  std::vector<PassTiming> passes;
  double gpu_total_ms = 0;  // first pass start to last pass end on the GPU
  double wall_ms = 0;       // execute() to fence signalled, as seen by the host
};

class FrameGraph {
 public:
  FrameGraph(gpu::Context& context, std::uint32_t frames_in_flight = 2);
  ~FrameGraph();
  FrameGraph(const FrameGraph&) = delete;
  FrameGraph& operator=(const FrameGraph&) = delete;

  template <class Data, class Setup, class Execute>
  const Data& addPass(const std::string& name, PassKind kind, Setup&& setup, Execute&& execute) {
    auto data = std::make_shared<Data>();
    const std::uint32_t index = beginPass(name, kind);
    PassBuilder builder(*this, index);
    setup(builder, *data);
    endPass(index, [data, exec = std::forward<Execute>(execute)](PassContext& ctx) { exec(*data, ctx); });
    return *data;
  }

  // Persistent resources owned by the caller: one per frame slot, or one shared by all.
  BufferHandle importBuffer(const std::string& name, std::vector<gpu::Buffer*> per_slot, ImportOptions options = {});
  ImageHandle importImage(const std::string& name, std::vector<gpu::Image*> per_slot, ImportOptions options = {});

  void compile();
  bool compiled() const { return compiled_; }
  const Plan& plan() const { return plan_; }
  std::string dot() const;
  Blackboard& blackboard() { return blackboard_; }

  std::uint32_t framesInFlight() const { return frames_in_flight_; }
  // Waits until the next slot is free (collecting the timings of its last frame) and
  // returns it; the caller may then fill that slot's imported inputs.
  std::uint32_t beginFrame();
  // Records and submits the slot returned by beginFrame(). Host passes run inline.
  void execute();
  // Waits for the most recently submitted frame and collects its timings.
  void wait();
  // Waits for every frame in flight.
  void waitAll();
  // Timings of the most recently completed frame.
  const FrameTimings& timings() const { return last_timings_; }
  // Per-pass GPU timestamps (on by default) for frames executed from now on. They are
  // the profiler, but cost time on some implementations (on lavapipe every
  // end-of-pass timestamp flushes), so latency-critical loops may turn them off; CPU
  // times and the frame's wall time are measured either way, gpu_ms is then 0.
  void setGpuTimestamps(bool enabled) { gpu_timestamps_ = enabled; }
  bool gpuTimestamps() const { return gpu_timestamps_; }

  struct Impl;  // internal; public so the implementation's helpers can name it

  const std::string& passName(std::uint32_t pass) const;
  const std::string& resourceName(std::uint32_t resource) const;
  std::size_t passCount() const;
  std::size_t resourceCount() const;

 private:
  friend class PassBuilder;
  friend class PassContext;

  std::uint32_t beginPass(const std::string& name, PassKind kind);
  void endPass(std::uint32_t pass, std::function<void(PassContext&)> execute);
  void createFrameResources();
  void collect(std::uint32_t slot);
  void record();  // execute()'s work; a failure drops the frame
  std::string_view firstPassName() const;  // of the plan, for GpuErrors
  std::string_view lastPassName() const;

  gpu::Context& context_;
  std::uint32_t frames_in_flight_;
  std::unique_ptr<Impl> impl_;
  Plan plan_;
  Blackboard blackboard_;
  FrameTimings last_timings_;
  bool compiled_ = false;
  bool gpu_timestamps_ = true;
};

}  // namespace sensable::graph
