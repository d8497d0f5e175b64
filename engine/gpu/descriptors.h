#pragma once
// Descriptor-set allocation from growable pools that are reset as a whole, once per
// frame slot, plus a small writer that fills a set with buffers and images.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <initializer_list>
#include <vector>

namespace sensable::gpu {

class Context;

class DescriptorAllocator {
 public:
  explicit DescriptorAllocator(Context& context, std::uint32_t sets_per_pool = 64);
  ~DescriptorAllocator();
  DescriptorAllocator(const DescriptorAllocator&) = delete;
  DescriptorAllocator& operator=(const DescriptorAllocator&) = delete;

  VkDescriptorSet allocate(VkDescriptorSetLayout layout);
  // Returns every set to the pools; the caller guarantees the GPU no longer uses them.
  void reset();
  std::size_t poolCount() const { return pools_.size(); }

 private:
  VkDescriptorPool createPool();
  VkDevice device_;
  std::uint32_t sets_per_pool_;
  std::vector<VkDescriptorPool> pools_;
  std::size_t current_ = 0;
};

class DescriptorWriter {
 public:
  DescriptorWriter& buffer(std::uint32_t binding, VkDescriptorType type, VkBuffer buffer,
                           VkDeviceSize offset = 0, VkDeviceSize range = VK_WHOLE_SIZE);
  DescriptorWriter& image(std::uint32_t binding, VkDescriptorType type, VkImageView view, VkImageLayout layout,
                          VkSampler sampler = VK_NULL_HANDLE);
  // Uniform or storage texel buffers.
  DescriptorWriter& texelBuffer(std::uint32_t binding, VkDescriptorType type, VkBufferView view);
  void update(VkDevice device, VkDescriptorSet set);

 private:
  struct Entry {
    std::uint32_t binding;
    VkDescriptorType type;
    VkDescriptorBufferInfo buffer;
    VkDescriptorImageInfo image;
    VkBufferView texel;
  };
  std::vector<Entry> entries_;
};

// A set for `layout` whose bindings 0..n-1 are the whole of `buffers`, as storage
// buffers: the shape of every front-end pass.
VkDescriptorSet storageBufferSet(VkDevice device, DescriptorAllocator& allocator, VkDescriptorSetLayout layout,
                                 std::initializer_list<VkBuffer> buffers);

}  // namespace sensable::gpu
