#include "engine/gpu/memory.h"

#include <algorithm>

#include "engine/core/error.h"
#include "engine/gpu/vk_check.h"

namespace sensable::gpu {
namespace {

VkDeviceSize alignUp(VkDeviceSize value, VkDeviceSize alignment) {
  return (value + alignment - 1) / alignment * alignment;
}

}  // namespace

MemoryAllocator::MemoryAllocator(VkPhysicalDevice physical, VkDevice device, VkDeviceSize block_size)
    : device_(device), block_size_(block_size) {
  vkGetPhysicalDeviceMemoryProperties(physical, &properties_);
}

MemoryAllocator::~MemoryAllocator() {
  for (auto& pool : pools_)
    for (auto& block : pool.blocks)
      if (block->memory != VK_NULL_HANDLE) vkFreeMemory(device_, block->memory, nullptr);
}

std::uint32_t MemoryAllocator::chooseMemoryType(std::uint32_t type_bits, MemoryUsage usage) const {
  VkMemoryPropertyFlags required = 0;
  VkMemoryPropertyFlags preferred = 0;
  switch (usage) {
    case MemoryUsage::DeviceLocal: preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT; break;
    case MemoryUsage::HostUpload:
      required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
      break;
    case MemoryUsage::HostReadback:
      required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
      preferred = VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
      break;
  }
  int best = -1;
  int best_score = -1;
  for (std::uint32_t i = 0; i < properties_.memoryTypeCount; ++i) {
    if (!(type_bits & (1u << i))) continue;
    const VkMemoryPropertyFlags flags = properties_.memoryTypes[i].propertyFlags;
    if ((flags & required) != required) continue;
    int score = (flags & preferred) == preferred ? 2 : 0;
    // Upload memory that is also device local (resizable BAR, unified memory) is read faster by shaders.
    if (usage == MemoryUsage::HostUpload && (flags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)) score += 1;
    if (score > best_score) {
      best = static_cast<int>(i);
      best_score = score;
    }
  }
  if (best < 0) throw Error("no Vulkan memory type satisfies the resource's requirements");
  return static_cast<std::uint32_t>(best);
}

std::uint32_t MemoryAllocator::newBlock(Pool& pool, VkDeviceSize size) {
  // Reuse the slot of a block that was returned to the driver, so indices stay stable.
  std::uint32_t index = 0;
  while (index < pool.blocks.size() && pool.blocks[index]->memory != VK_NULL_HANDLE) ++index;
  if (index == pool.blocks.size()) pool.blocks.push_back(std::make_unique<Block>());
  Block* block = pool.blocks[index].get();
  VkMemoryAllocateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  info.allocationSize = size;
  info.memoryTypeIndex = pool.memory_type;
  SENSABLE_VK_CHECK(vkAllocateMemory(device_, &info, nullptr, &block->memory));
  block->size = size;
  block->free_ranges[0] = size;
  if (properties_.memoryTypes[pool.memory_type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) {
    void* ptr = nullptr;
    SENSABLE_VK_CHECK(vkMapMemory(device_, block->memory, 0, VK_WHOLE_SIZE, 0, &ptr));
    block->mapped = static_cast<std::uint8_t*>(ptr);
  }
  return index;
}

bool MemoryAllocator::carve(Block& block, VkDeviceSize size, VkDeviceSize alignment, VkDeviceSize& offset) {
  for (auto it = block.free_ranges.begin(); it != block.free_ranges.end(); ++it) {
    const VkDeviceSize start = alignUp(it->first, alignment);
    const VkDeviceSize end = it->first + it->second;
    if (start + size > end) continue;
    const VkDeviceSize range_start = it->first;
    block.free_ranges.erase(it);
    if (start > range_start) block.free_ranges[range_start] = start - range_start;
    if (start + size < end) block.free_ranges[start + size] = end - (start + size);
    offset = start;
    return true;
  }
  return false;
}

Allocation MemoryAllocator::allocate(const VkMemoryRequirements& requirements, MemoryUsage usage,
                                     ResourceTiling tiling) {
  std::lock_guard lock(mutex_);
  const std::uint32_t type = chooseMemoryType(requirements.memoryTypeBits, usage);
  std::uint32_t pool_index = 0;
  while (pool_index < pools_.size() &&
         !(pools_[pool_index].memory_type == type && pools_[pool_index].tiling == tiling))
    ++pool_index;
  if (pool_index == pools_.size()) pools_.push_back(Pool{type, tiling, {}});
  Pool& pool = pools_[pool_index];

  const VkDeviceSize alignment = std::max<VkDeviceSize>(requirements.alignment, 1);
  VkDeviceSize offset = 0;
  std::uint32_t block_index = 0;
  for (; block_index < pool.blocks.size(); ++block_index)
    if (pool.blocks[block_index]->memory != VK_NULL_HANDLE &&
        carve(*pool.blocks[block_index], requirements.size, alignment, offset))
      break;
  if (block_index == pool.blocks.size()) {
    block_index = newBlock(pool, std::max(block_size_, alignUp(requirements.size, alignment)));
    if (!carve(*pool.blocks[block_index], requirements.size, alignment, offset))
      throw Error("memory block too small for its allocation");
  }
  Block& block = *pool.blocks[block_index];
  ++block.live;
  Allocation a;
  a.memory = block.memory;
  a.offset = offset;
  a.size = requirements.size;
  a.mapped = block.mapped ? block.mapped + offset : nullptr;
  a.memory_type = type;
  a.pool = pool_index;
  a.block = block_index;
  return a;
}

void MemoryAllocator::free(const Allocation& allocation) {
  if (!allocation) return;
  std::lock_guard lock(mutex_);
  Block& block = *pools_.at(allocation.pool).blocks.at(allocation.block);
  auto [it, inserted] = block.free_ranges.emplace(allocation.offset, allocation.size);
  if (!inserted) throw Error("double free of device memory");
  // Coalesce with the following and the preceding free range.
  auto next = std::next(it);
  if (next != block.free_ranges.end() && it->first + it->second == next->first) {
    it->second += next->second;
    block.free_ranges.erase(next);
  }
  if (it != block.free_ranges.begin()) {
    auto prev = std::prev(it);
    if (prev->first + prev->second == it->first) {
      prev->second += it->second;
      block.free_ranges.erase(it);
    }
  }
  --block.live;
  // Blocks beyond the first of a pool are returned to the driver once empty.
  if (block.live == 0 && allocation.block > 0) {
    vkFreeMemory(device_, block.memory, nullptr);
    block.memory = VK_NULL_HANDLE;
    block.mapped = nullptr;
    block.free_ranges.clear();
  }
}

MemoryStats MemoryAllocator::stats() const {
  std::lock_guard lock(mutex_);
  MemoryStats s;
  for (const auto& pool : pools_) {
    for (const auto& block : pool.blocks) {
      if (block->memory == VK_NULL_HANDLE) continue;
      ++s.blocks;
      s.reserved += block->size;
      VkDeviceSize free_bytes = 0;
      for (const auto& [offset, size] : block->free_ranges) free_bytes += size;
      s.in_use += block->size - free_bytes;
      s.live_allocations += block->live;
    }
  }
  return s;
}

}  // namespace sensable::gpu
