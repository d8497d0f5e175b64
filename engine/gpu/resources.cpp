#include "engine/gpu/resources.h"

#include <string>
#include <utility>

#include "engine/gpu/context.h"
#include "engine/gpu/vk_check.h"

namespace sensable::gpu {

Buffer::Buffer(Context& context, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUsage memory)
    : context_(&context), size_(size) {
  if (size == 0) throw Error("cannot create a buffer of size 0");
  VkBufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  SENSABLE_VK_CHECK(vkCreateBuffer(context.device(), &info, nullptr, &buffer_));
  VkMemoryRequirements req{};
  vkGetBufferMemoryRequirements(context.device(), buffer_, &req);
  try {
    allocation_ = context.memory().allocate(req, memory, ResourceTiling::Linear);
    SENSABLE_VK_CHECK(vkBindBufferMemory(context.device(), buffer_, allocation_.memory, allocation_.offset));
  } catch (...) {
    release();
    throw;
  }
}

Buffer::~Buffer() { release(); }

Buffer::Buffer(Buffer&& other) noexcept
    : context_(std::exchange(other.context_, nullptr)),
      buffer_(std::exchange(other.buffer_, VK_NULL_HANDLE)),
      size_(std::exchange(other.size_, 0)),
      allocation_(std::exchange(other.allocation_, {})) {}

Buffer& Buffer::operator=(Buffer&& other) noexcept {
  if (this != &other) {
    release();
    context_ = std::exchange(other.context_, nullptr);
    buffer_ = std::exchange(other.buffer_, VK_NULL_HANDLE);
    size_ = std::exchange(other.size_, 0);
    allocation_ = std::exchange(other.allocation_, {});
  }
  return *this;
}

void Buffer::release() {
  if (!context_) return;
  if (buffer_) vkDestroyBuffer(context_->device(), buffer_, nullptr);
  context_->memory().free(allocation_);
  buffer_ = VK_NULL_HANDLE;
  allocation_ = {};
  context_ = nullptr;
}

VkImageAspectFlags aspectOf(VkFormat format) {
  switch (format) {
    case VK_FORMAT_D16_UNORM:
    case VK_FORMAT_D32_SFLOAT:
    case VK_FORMAT_X8_D24_UNORM_PACK32: return VK_IMAGE_ASPECT_DEPTH_BIT;
    case VK_FORMAT_D24_UNORM_S8_UINT:
    case VK_FORMAT_D32_SFLOAT_S8_UINT: return VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT;
    default: return VK_IMAGE_ASPECT_COLOR_BIT;
  }
}

VkImageView createImageView(VkDevice device, VkImage image, VkFormat format, std::uint32_t mip_levels) {
  VkImageViewCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
  info.image = image;
  info.viewType = VK_IMAGE_VIEW_TYPE_2D;
  info.format = format;
  info.subresourceRange = {aspectOf(format), 0, mip_levels, 0, 1};
  VkImageView view = VK_NULL_HANDLE;
  SENSABLE_VK_CHECK(vkCreateImageView(device, &info, nullptr, &view));
  return view;
}

namespace {
VkDeviceSize texelBytes(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R8_UINT: return 1;
    case VK_FORMAT_R16_UINT: return 2;
    case VK_FORMAT_R32_UINT:
    case VK_FORMAT_R32_SFLOAT: return 4;
    case VK_FORMAT_R32G32_UINT: return 8;
    case VK_FORMAT_R32G32B32A32_UINT:
    case VK_FORMAT_R32G32B32A32_SFLOAT: return 16;
    default: throw Error("texel buffer view: unsupported format " + std::to_string(static_cast<int>(format)));
  }
}
}  // namespace

VkBufferView createBufferView(const Context& context, VkBuffer buffer, VkDeviceSize size, VkFormat format) {
  const VkDeviceSize texels = size / texelBytes(format);
  const VkDeviceSize limit = context.limits().maxTexelBufferElements;
  if (texels > limit)
    throw Error("texel buffer view of " + std::to_string(texels) + " texels exceeds the device's maxTexelBufferElements (" +
                std::to_string(limit) + ")");
  VkBufferViewCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO;
  info.buffer = buffer;
  info.format = format;
  info.offset = 0;
  info.range = texels * texelBytes(format);
  VkBufferView view = VK_NULL_HANDLE;
  SENSABLE_VK_CHECK(vkCreateBufferView(context.device(), &info, nullptr, &view));
  return view;
}

Image::Image(Context& context, const ImageDesc& desc) : context_(&context), desc_(desc) {
  if (desc.width == 0 || desc.height == 0) throw Error("cannot create an image with a zero dimension");
  VkImageCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO;
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = desc.format;
  info.extent = {desc.width, desc.height, 1};
  info.mipLevels = desc.mip_levels;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = desc.usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  SENSABLE_VK_CHECK(vkCreateImage(context.device(), &info, nullptr, &image_));
  VkMemoryRequirements req{};
  vkGetImageMemoryRequirements(context.device(), image_, &req);
  try {
    allocation_ = context.memory().allocate(req, MemoryUsage::DeviceLocal, ResourceTiling::Optimal);
    SENSABLE_VK_CHECK(vkBindImageMemory(context.device(), image_, allocation_.memory, allocation_.offset));
    view_ = createImageView(context.device(), image_, desc.format, desc.mip_levels);
  } catch (...) {
    release();
    throw;
  }
}

Image::~Image() { release(); }

Image::Image(Image&& other) noexcept
    : context_(std::exchange(other.context_, nullptr)),
      image_(std::exchange(other.image_, VK_NULL_HANDLE)),
      view_(std::exchange(other.view_, VK_NULL_HANDLE)),
      desc_(other.desc_),
      allocation_(std::exchange(other.allocation_, {})) {}

Image& Image::operator=(Image&& other) noexcept {
  if (this != &other) {
    release();
    context_ = std::exchange(other.context_, nullptr);
    image_ = std::exchange(other.image_, VK_NULL_HANDLE);
    view_ = std::exchange(other.view_, VK_NULL_HANDLE);
    desc_ = other.desc_;
    allocation_ = std::exchange(other.allocation_, {});
  }
  return *this;
}

void Image::release() {
  if (!context_) return;
  if (view_) vkDestroyImageView(context_->device(), view_, nullptr);
  if (image_) vkDestroyImage(context_->device(), image_, nullptr);
  context_->memory().free(allocation_);
  view_ = VK_NULL_HANDLE;
  image_ = VK_NULL_HANDLE;
  allocation_ = {};
  context_ = nullptr;
}

Sampler::Sampler(Context& context, VkFilter filter, VkSamplerAddressMode address) : device_(context.device()) {
  VkSamplerCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO;
  info.magFilter = filter;
  info.minFilter = filter;
  info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  info.addressModeU = address;
  info.addressModeV = address;
  info.addressModeW = address;
  info.borderColor = VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;
  info.maxLod = VK_LOD_CLAMP_NONE;
  SENSABLE_VK_CHECK(vkCreateSampler(device_, &info, nullptr, &sampler_));
}

Sampler::~Sampler() { vkDestroySampler(device_, sampler_, nullptr); }

}  // namespace sensable::gpu
