#include "engine/gpu/descriptors.h"

#include "engine/gpu/context.h"
#include "engine/gpu/vk_check.h"

namespace sensable::gpu {

DescriptorAllocator::DescriptorAllocator(Context& context, std::uint32_t sets_per_pool)
    : device_(context.device()), sets_per_pool_(sets_per_pool) {}

DescriptorAllocator::~DescriptorAllocator() {
  for (VkDescriptorPool pool : pools_) vkDestroyDescriptorPool(device_, pool, nullptr);
}

VkDescriptorPool DescriptorAllocator::createPool() {
  const VkDescriptorPoolSize sizes[] = {
      {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, sets_per_pool_ * 8},
      {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, sets_per_pool_ * 2},
      {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, sets_per_pool_ * 4},
      {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, sets_per_pool_ * 4},
      {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, sets_per_pool_ * 8},
      {VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, sets_per_pool_ * 4},
  };
  VkDescriptorPoolCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  info.maxSets = sets_per_pool_;
  info.poolSizeCount = static_cast<std::uint32_t>(std::size(sizes));
  info.pPoolSizes = sizes;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  SENSABLE_VK_CHECK(vkCreateDescriptorPool(device_, &info, nullptr, &pool));
  pools_.push_back(pool);
  return pool;
}

VkDescriptorSet DescriptorAllocator::allocate(VkDescriptorSetLayout layout) {
  for (;;) {
    if (current_ == pools_.size()) createPool();
    VkDescriptorSetAllocateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    info.descriptorPool = pools_[current_];
    info.descriptorSetCount = 1;
    info.pSetLayouts = &layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    const VkResult r = vkAllocateDescriptorSets(device_, &info, &set);
    if (r == VK_SUCCESS) return set;
    if (r != VK_ERROR_OUT_OF_POOL_MEMORY && r != VK_ERROR_FRAGMENTED_POOL) throwVulkanError(r, "vkAllocateDescriptorSets");
    ++current_;  // this pool is full: move on to the next (created on demand)
  }
}

void DescriptorAllocator::reset() {
  for (VkDescriptorPool pool : pools_) SENSABLE_VK_CHECK(vkResetDescriptorPool(device_, pool, 0));
  current_ = 0;
}

DescriptorWriter& DescriptorWriter::buffer(std::uint32_t binding, VkDescriptorType type, VkBuffer buffer,
                                           VkDeviceSize offset, VkDeviceSize range) {
  entries_.push_back({binding, type, {buffer, offset, range}, {}, VK_NULL_HANDLE});
  return *this;
}

DescriptorWriter& DescriptorWriter::image(std::uint32_t binding, VkDescriptorType type, VkImageView view,
                                          VkImageLayout layout, VkSampler sampler) {
  entries_.push_back({binding, type, {}, {sampler, view, layout}, VK_NULL_HANDLE});
  return *this;
}

DescriptorWriter& DescriptorWriter::texelBuffer(std::uint32_t binding, VkDescriptorType type, VkBufferView view) {
  entries_.push_back({binding, type, {}, {}, view});
  return *this;
}

void DescriptorWriter::update(VkDevice device, VkDescriptorSet set) {
  std::vector<VkWriteDescriptorSet> writes;
  writes.reserve(entries_.size());
  for (const Entry& e : entries_) {
    VkWriteDescriptorSet w{};
    w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w.dstSet = set;
    w.dstBinding = e.binding;
    w.descriptorCount = 1;
    w.descriptorType = e.type;
    if (e.texel) w.pTexelBufferView = &e.texel;
    else if (e.image.imageView) w.pImageInfo = &e.image;
    else w.pBufferInfo = &e.buffer;
    writes.push_back(w);
  }
  vkUpdateDescriptorSets(device, static_cast<std::uint32_t>(writes.size()), writes.data(), 0, nullptr);
}

VkDescriptorSet storageBufferSet(VkDevice device, DescriptorAllocator& allocator, VkDescriptorSetLayout layout,
                                 std::initializer_list<VkBuffer> buffers) {
  VkDescriptorSet set = allocator.allocate(layout);
  DescriptorWriter writer;
  std::uint32_t binding = 0;
  for (VkBuffer b : buffers) writer.buffer(binding++, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, b);
  writer.update(device, set);
  return set;
}

}  // namespace sensable::gpu
