#pragma once
// Turns failed Vulkan calls into a GpuError naming the call, the result code and the
// work under way (GpuWork).
#include <vulkan/vulkan.h>

#include <string>

#include "engine/gpu/gpu_error.h"
#ifdef SENSABLE_FAULT_INJECTION
#include "engine/gpu/fault_injection.h"
#endif

namespace sensable::gpu {

const char* resultName(VkResult result);

[[noreturn]] void throwVulkanError(VkResult result, const char* call);

}  // namespace sensable::gpu

#ifdef SENSABLE_FAULT_INJECTION
// An injected fault stands in for the call (fault_injection.h).
#define SENSABLE_VK_RESULT_(call)                                                          \
  [&] {                                                                                    \
    const VkResult sensable_vk_injected_ = ::sensable::gpu::fault::take(#call);            \
    return sensable_vk_injected_ != VK_SUCCESS ? sensable_vk_injected_ : (call);           \
  }()
#else
#define SENSABLE_VK_RESULT_(call) (call)
#endif

#define SENSABLE_VK_CHECK(call)                                              \
  do {                                                                       \
    const VkResult sensable_vk_result_ = SENSABLE_VK_RESULT_(call);          \
    if (sensable_vk_result_ != VK_SUCCESS)                                   \
      ::sensable::gpu::throwVulkanError(sensable_vk_result_, #call);         \
  } while (0)
