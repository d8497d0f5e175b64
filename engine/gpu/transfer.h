#pragma once
// Blocking staging upload and readback for setup-time data (models, remap tables,
// test fixtures). Per-frame traffic goes through frame-graph transfer passes instead.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <vector>

namespace sensable::gpu {

class Context;
class Buffer;
class Image;

void uploadBuffer(Context& context, const Buffer& dst, std::span<const std::uint8_t> data, VkDeviceSize offset = 0);
std::vector<std::uint8_t> readbackBuffer(Context& context, const Buffer& src);

// Uploads tightly packed texels of mip 0 and leaves the image in `final_layout`.
void uploadImage(Context& context, const Image& dst, std::span<const std::uint8_t> texels, VkImageLayout final_layout);
// Reads mip 0 back as tightly packed texels; the image must be in `layout`, and stays there.
std::vector<std::uint8_t> readbackImage(Context& context, const Image& src, VkImageLayout layout,
                                        std::uint32_t texel_bytes);

// One image layout transition with a full memory dependency between the given stages.
void transitionImage(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from,
                     VkImageLayout to, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                     VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);

}  // namespace sensable::gpu
