#include "engine/gpu/device_selection.h"

#include <algorithm>
#include <cctype>

#include "engine/core/error.h"

namespace sensable::gpu {
namespace {

int typeRank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
  }
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Returns why the device cannot run Sensable, or an empty string.
std::string checkRequirements(VkPhysicalDevice device, std::uint32_t api_version, std::uint32_t& family) {
  if (api_version < VK_API_VERSION_1_3) return "needs Vulkan 1.3";
  VkPhysicalDeviceVulkan13Features f13{};
  f13.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES;
  VkPhysicalDeviceVulkan12Features f12{};
  f12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
  f12.pNext = &f13;
  VkPhysicalDeviceFeatures2 features{};
  features.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
  features.pNext = &f12;
  vkGetPhysicalDeviceFeatures2(device, &features);
  if (!f13.synchronization2) return "lacks synchronization2";
  if (!f13.dynamicRendering) return "lacks dynamicRendering";
  if (!f12.hostQueryReset) return "lacks hostQueryReset";

  std::uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
  for (std::uint32_t i = 0; i < count; ++i) {
    const VkQueueFlags needed = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    if ((families[i].queueFlags & needed) == needed) {
      family = i;
      return {};
    }
  }
  return "has no queue family with graphics and compute";
}

}  // namespace

const char* deviceTypeName(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

std::vector<DeviceCandidate> describeDevices(VkInstance instance) {
  std::uint32_t count = 0;
  vkEnumeratePhysicalDevices(instance, &count, nullptr);
  std::vector<VkPhysicalDevice> devices(count);
  vkEnumeratePhysicalDevices(instance, &count, devices.data());

  std::vector<DeviceCandidate> out;
  for (std::uint32_t i = 0; i < count; ++i) {
    VkPhysicalDeviceDriverProperties driver{};
    driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
    VkPhysicalDeviceProperties2 props{};
    props.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
    props.pNext = &driver;
    vkGetPhysicalDeviceProperties2(devices[i], &props);
    DeviceCandidate c;
    c.handle = devices[i];
    c.index = i;
    c.name = props.properties.deviceName;
    c.type = props.properties.deviceType;
    c.api_version = props.properties.apiVersion;
    c.driver = std::string(driver.driverName) + " " + driver.driverInfo;
    c.limits = props.properties.limits;
    c.unsuitable_reason = checkRequirements(devices[i], c.api_version, c.queue_family);
    out.push_back(std::move(c));
  }
  return out;
}

std::size_t chooseDevice(const std::vector<DeviceCandidate>& candidates, const std::string& request) {
  if (!request.empty()) {
    const bool is_index = std::all_of(request.begin(), request.end(), [](unsigned char c) { return std::isdigit(c); });
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const bool match = is_index ? std::to_string(candidates[i].index) == request
                                  : lower(candidates[i].name).find(lower(request)) != std::string::npos;
      if (!match) continue;
      if (!candidates[i].suitable())
        throw InputError("device selection", "--device/SENSABLE_DEVICE",
                         "'" + request + "' matches " + candidates[i].name + ", which " + candidates[i].unsuitable_reason);
      return i;
    }
    throw InputError("device selection", "--device/SENSABLE_DEVICE",
                     "no Vulkan device matches '" + request + "' (run 'sensable devices' to list them)");
  }
  std::size_t best = candidates.size();
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (!candidates[i].suitable()) continue;
    if (best == candidates.size() || typeRank(candidates[i].type) > typeRank(candidates[best].type)) best = i;
  }
  if (best == candidates.size())
    throw Error("no suitable Vulkan device: install mesa-vulkan-drivers for lavapipe or a GPU driver "
                "(run 'sensable devices' for details)");
  return best;
}

}  // namespace sensable::gpu
