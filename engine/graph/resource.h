#pragma once
// Virtual resources of the frame graph: handles, descriptions and how passes access them.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <limits>

namespace sensable::graph {

enum class PassKind { Compute, Graphics, Transfer, Host };

// How a pass uses a resource. Together with the pass kind this fixes the pipeline
// stages, access masks, image layout and usage flags the graph derives.
enum class Access {
  StorageRead,
  StorageWrite,
  StorageReadWrite,
  UniformRead,
  SampledRead,
  IndirectRead,
  TransferRead,
  TransferWrite,
  ColorAttachment,
  DepthAttachment,
  VertexRead,
  IndexRead,
  HostRead,
  HostWrite,
};

bool accessWrites(Access access);
bool accessReads(Access access);
const char* accessName(Access access);

// A versioned reference to a virtual resource. PassBuilder::write returns a new
// version; reading or writing through an older one is refused, so every hazard is
// visible in the code that builds the graph.
struct ResourceHandle {
  static constexpr std::uint32_t kInvalid = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t index = kInvalid;
  std::uint32_t version = 0;
  bool valid() const { return index != kInvalid; }
  friend bool operator==(const ResourceHandle&, const ResourceHandle&) = default;
};
struct BufferHandle : ResourceHandle {};
struct ImageHandle : ResourceHandle {};

struct BufferDesc {
  VkDeviceSize size = 0;
};

struct ImageDesc {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  VkFormat format = VK_FORMAT_R8_UNORM;
  std::uint32_t mip_levels = 1;
};

// Stages, accesses and layout implied by one access from a pass of a given kind.
struct AccessScope {
  VkPipelineStageFlags2 stages = 0;
  VkAccessFlags2 access = 0;
  VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkBufferUsageFlags buffer_usage = 0;
  VkImageUsageFlags image_usage = 0;
};
AccessScope scopeOf(PassKind kind, Access access);

}  // namespace sensable::graph
