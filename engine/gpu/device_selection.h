#pragma once
// Ranks the physical devices of an instance: discrete > integrated > virtual > CPU
// (lavapipe), skipping those that lack what Sensable needs. The user can override the
// choice by index or by a case-insensitive substring of the device name.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <vector>

namespace sensable::gpu {

struct DeviceCandidate {
  VkPhysicalDevice handle = VK_NULL_HANDLE;
  std::uint32_t index = 0;
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  std::uint32_t api_version = 0;
  std::string driver;
  VkPhysicalDeviceLimits limits{};
  std::uint32_t queue_family = 0;     // a family with graphics + compute
  std::string unsuitable_reason;      // empty when the device can run Sensable
  bool suitable() const { return unsuitable_reason.empty(); }
};

const char* deviceTypeName(VkPhysicalDeviceType type);

std::vector<DeviceCandidate> describeDevices(VkInstance instance);

// Index into `candidates` of the device to use. `request` is empty (automatic), a
// decimal index, or a name substring. Throws InputError when the request matches no
// suitable device, and Error when no device is suitable at all.
std::size_t chooseDevice(const std::vector<DeviceCandidate>& candidates, const std::string& request);

}  // namespace sensable::gpu
