#pragma once
// Internal state of FrameGraph, shared by its compile, execute and dot sources.
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/gpu/descriptors.h"
#include "engine/gpu/memory.h"
#include "engine/gpu/resources.h"
#include "engine/gpu/timestamps.h"
#include "engine/graph/frame_graph.h"

namespace sensable::graph {

struct AccessRecord {
  std::uint32_t resource = 0;
  Access access = Access::StorageRead;
};

struct PassNode {
  std::string name;
  PassKind kind = PassKind::Compute;
  std::vector<AccessRecord> accesses;
  std::vector<std::uint32_t> depends_on;  // passes that must run first
  bool side_effect = false;
  std::function<void(PassContext&)> execute;
};

struct ResourceNode {
  std::string name;
  bool is_image = false;
  BufferDesc buffer;
  ImageDesc image;
  bool imported = false;
  ImportOptions options;
  std::vector<gpu::Buffer*> imported_buffers;
  std::vector<gpu::Image*> imported_images;
  // Per version: the pass that produced it (-1: none) and the passes that read it.
  std::vector<std::int64_t> producer{-1};
  std::vector<std::vector<std::uint32_t>> readers{{}};
  std::uint32_t version() const { return static_cast<std::uint32_t>(producer.size() - 1); }
};

// Physical objects of one frame slot.
struct FrameSlot {
  std::vector<VkBuffer> buffers;     // per resource (null for images / unused)
  std::vector<VkImage> images;       // per resource
  std::vector<VkImageView> views;    // per resource
  std::map<std::pair<std::uint32_t, VkFormat>, VkBufferView> texel_views;  // (resource, format)
  std::vector<gpu::Allocation> memory;  // per transient memory group
  std::unique_ptr<gpu::DescriptorAllocator> descriptors;
  std::unique_ptr<gpu::TimestampPool> timestamps;
  bool timed = false;  // the frame in this slot wrote GPU timestamps
  VkCommandPool pool = VK_NULL_HANDLE;
  std::vector<VkCommandBuffer> cmds;  // one per segment (host passes split segments)
  VkFence fence = VK_NULL_HANDLE;
  bool pending = false;
  std::vector<double> cpu_ms;  // per step
  std::chrono::steady_clock::time_point submitted;
};

struct FrameGraph::Impl {
  std::vector<PassNode> passes;
  std::vector<ResourceNode> resources;
  std::vector<FrameSlot> slots;
  std::vector<std::uint32_t> group_memory_type;
  std::vector<gpu::ResourceTiling> group_tiling;
  std::uint32_t next_slot = 0;
  std::int64_t current_slot = -1;  // slot between beginFrame() and execute()
  std::int64_t last_submitted = -1;

  void checkHandle(const ResourceHandle& h, bool image, const std::string& pass) const;
};

}  // namespace sensable::graph
