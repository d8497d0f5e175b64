#pragma once
// Sub-allocating device-memory manager. Each memory type gets large blocks (64 MiB by
// default) that resources are carved from with a first-fit free list; only resources
// larger than a block get a dedicated allocation. Buffers and optimally tiled images
// live in separate blocks so bufferImageGranularity never has to be padded for.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

namespace sensable::gpu {

enum class MemoryUsage {
  DeviceLocal,   // GPU-only resources
  HostUpload,    // host writes, GPU reads (staging, per-frame inputs)
  HostReadback,  // GPU writes, host reads (results)
};

enum class ResourceTiling { Linear, Optimal };  // buffers are Linear

struct Allocation {
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize offset = 0;
  VkDeviceSize size = 0;
  std::uint8_t* mapped = nullptr;  // host pointer at `offset`, or null when not host visible
  std::uint32_t memory_type = 0;
  std::uint32_t pool = 0;   // internal: which pool of blocks
  std::uint32_t block = 0;  // internal: which block in the pool
  explicit operator bool() const { return memory != VK_NULL_HANDLE; }
};

struct MemoryStats {
  std::size_t blocks = 0;            // VkDeviceMemory objects alive
  VkDeviceSize reserved = 0;         // bytes in those blocks
  VkDeviceSize in_use = 0;           // bytes handed out
  std::size_t live_allocations = 0;
};

class MemoryAllocator {
 public:
  static constexpr VkDeviceSize kDefaultBlockSize = 64ull << 20;

  MemoryAllocator(VkPhysicalDevice physical, VkDevice device, VkDeviceSize block_size = kDefaultBlockSize);
  ~MemoryAllocator();
  MemoryAllocator(const MemoryAllocator&) = delete;
  MemoryAllocator& operator=(const MemoryAllocator&) = delete;

  Allocation allocate(const VkMemoryRequirements& requirements, MemoryUsage usage, ResourceTiling tiling);
  void free(const Allocation& allocation);

  std::uint32_t chooseMemoryType(std::uint32_t type_bits, MemoryUsage usage) const;
  MemoryStats stats() const;
  VkDeviceSize blockSize() const { return block_size_; }

 private:
  struct Block {
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    std::uint8_t* mapped = nullptr;
    std::map<VkDeviceSize, VkDeviceSize> free_ranges;  // offset -> size, coalesced
    std::size_t live = 0;
  };
  struct Pool {
    std::uint32_t memory_type = 0;
    ResourceTiling tiling = ResourceTiling::Linear;
    std::vector<std::unique_ptr<Block>> blocks;
  };

  std::uint32_t newBlock(Pool& pool, VkDeviceSize size);
  static bool carve(Block& block, VkDeviceSize size, VkDeviceSize alignment, VkDeviceSize& offset);

  VkDevice device_;
  VkPhysicalDeviceMemoryProperties properties_{};
  VkDeviceSize block_size_;
  std::vector<Pool> pools_;
  mutable std::mutex mutex_;
};

}  // namespace sensable::gpu
