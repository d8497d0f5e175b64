#pragma once
// Turns failed Vulkan calls into sensable::Error with the call and the result code.
#include <vulkan/vulkan.h>

#include <string>

#include "engine/core/error.h"

namespace sensable::gpu {

const char* resultName(VkResult result);

[[noreturn]] void throwVulkanError(VkResult result, const char* call);

}  // namespace sensable::gpu

#define SENSABLE_VK_CHECK(call)                                              \
  do {                                                                       \
    const VkResult sensable_vk_result_ = (call);                             \
    if (sensable_vk_result_ != VK_SUCCESS)                                   \
      ::sensable::gpu::throwVulkanError(sensable_vk_result_, #call);         \
  } while (0)
