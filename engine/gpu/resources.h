#pragma once
// RAII buffers, images and samplers whose memory comes from the Context's sub-allocator.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>

#include "engine/gpu/memory.h"

namespace sensable::gpu {

class Context;

class Buffer {
 public:
  Buffer() = default;
  Buffer(Context& context, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUsage memory);
  ~Buffer();
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  // Host pointer for host-visible buffers (persistently mapped, coherent), else null.
  std::uint8_t* mapped() const { return allocation_.mapped; }
  std::span<std::uint8_t> bytes() const { return {allocation_.mapped, allocation_.mapped ? size_ : 0}; }
  const Allocation& allocation() const { return allocation_; }

 private:
  void release();
  Context* context_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  Allocation allocation_;
};

struct ImageDesc {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  VkFormat format = VK_FORMAT_R8_UNORM;
  VkImageUsageFlags usage = 0;
  std::uint32_t mip_levels = 1;
};

VkImageAspectFlags aspectOf(VkFormat format);

class Image {
 public:
  Image() = default;
  Image(Context& context, const ImageDesc& desc);
  ~Image();
  Image(Image&& other) noexcept;
  Image& operator=(Image&& other) noexcept;
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;

  VkImage handle() const { return image_; }
  VkImageView view() const { return view_; }
  const ImageDesc& desc() const { return desc_; }

 private:
  void release();
  Context* context_ = nullptr;
  VkImage image_ = VK_NULL_HANDLE;
  VkImageView view_ = VK_NULL_HANDLE;
  ImageDesc desc_;
  Allocation allocation_;
};

// Creates a 2D view of the whole image (used for images whose memory the graph binds).
VkImageView createImageView(VkDevice device, VkImage image, VkFormat format, std::uint32_t mip_levels);

// A texel-buffer view of the whole of `buffer` (`size` bytes) as unsigned-integer
// texels of `format` (R8, R16, R32, R32G32 or R32G32B32A32 _UINT; R32 or R32G32B32A32
// _SFLOAT). On CPU
// implementations texel fetches vectorise where storage-buffer loads run lane by
// lane. Refuses views longer than maxTexelBufferElements.
VkBufferView createBufferView(const Context& context, VkBuffer buffer, VkDeviceSize size, VkFormat format);

class Sampler {
 public:
  Sampler(Context& context, VkFilter filter, VkSamplerAddressMode address);
  ~Sampler();
  Sampler(const Sampler&) = delete;
  Sampler& operator=(const Sampler&) = delete;
  VkSampler handle() const { return sampler_; }

 private:
  VkDevice device_;
  VkSampler sampler_ = VK_NULL_HANDLE;
};

}  // namespace sensable::gpu
