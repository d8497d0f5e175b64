#pragma once
// Test builds only (SENSABLE_FAULT_INJECTION, on where the test suite is built):
// makes a chosen Vulkan call fail, so that tests can show how device loss and
// exhausted memory are reported and survived. Every call checked by
// SENSABLE_VK_CHECK passes through take(); an armed fault replaces the nth matching
// call (the call is not made) by the given result, once.
#include <vulkan/vulkan.h>

#include <string_view>

namespace sensable::gpu::fault {

// The `nth` (from 1) checked call to the Vulkan function `function` from now on
// returns `result` instead. Replaces any fault still armed.
void inject(std::string_view function, int nth, VkResult result);
void clear();
bool pending();  // armed and not fired yet

// For SENSABLE_VK_CHECK: the result to report instead of making `expression`, or VK_SUCCESS.
VkResult take(const char* expression);

}  // namespace sensable::gpu::fault
