#pragma once
// The result of FrameGraph::compile(), kept as plain data so tests and the DOT dump
// can inspect ordering, culling, barriers, lifetimes and aliasing.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <vector>

namespace sensable::graph {

struct Barrier {
  std::uint32_t resource = 0;
  bool image = false;
  VkPipelineStageFlags2 src_stages = 0;
  VkAccessFlags2 src_access = 0;
  VkPipelineStageFlags2 dst_stages = 0;
  VkAccessFlags2 dst_access = 0;
  VkImageLayout old_layout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImageLayout new_layout = VK_IMAGE_LAYOUT_UNDEFINED;
  // Set when the resource's memory was last used by another (aliased) resource.
  bool aliasing = false;
  std::uint32_t previous_resource = 0;
};

struct PlannedPass {
  std::uint32_t pass = 0;
  std::vector<Barrier> barriers;  // recorded before the pass
};

struct ResourcePlan {
  bool used = false;       // accessed by a kept pass
  bool imported = false;
  std::uint32_t first = 0;  // index into Plan::steps of the first and last use
  std::uint32_t last = 0;
  // Transient resources: placement inside the graph's per-slot memory of `group`.
  std::uint32_t memory_group = 0;
  VkDeviceSize offset = 0;
  VkDeviceSize size = 0;
  std::int64_t aliases = -1;  // resource whose memory this one reuses, or -1
};

struct Plan {
  std::vector<PlannedPass> steps;       // kept passes, in execution order
  std::vector<bool> culled;             // per declared pass
  std::vector<ResourcePlan> resources;  // per declared resource
  std::vector<Barrier> final_barriers;  // after the last pass (host readback, steady layouts)
  std::vector<VkDeviceSize> group_bytes;  // transient memory per group and slot
};

}  // namespace sensable::graph
