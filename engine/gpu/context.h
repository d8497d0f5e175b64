#pragma once
// The Vulkan instance and logical device Sensable runs on. Headless: no surface or
// window-system extension is requested, so it runs on servers, robots and lavapipe.
#include <vulkan/vulkan.h>

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/gpu/device_selection.h"
#include "engine/gpu/memory.h"

namespace sensable::gpu {

class PipelineCache;
class PassFormCache;

struct ContextOptions {
  // Enable VK_LAYER_KHRONOS_validation (with synchronisation validation) and route its
  // messages to spdlog. Also switched on by SENSABLE_VALIDATION=1.
  bool validation = false;
  // Device override: index or name substring; empty falls back to SENSABLE_DEVICE, then
  // to automatic choice.
  std::string device;
  // Where the pipeline cache is kept; empty picks sensable::cacheRoot()
  // ($SENSABLE_CACHE_DIR, $XDG_CACHE_HOME/sensable or ~/.cache/sensable); "off"
  // disables the on-disk cache.
  std::string pipeline_cache_dir;
};

class Context {
 public:
  explicit Context(const ContextOptions& options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physicalDevice() const { return device_info_.handle; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  std::uint32_t queueFamily() const { return device_info_.queue_family; }
  const DeviceCandidate& deviceInfo() const { return device_info_; }
  const VkPhysicalDeviceLimits& limits() const { return device_info_.limits; }
  MemoryAllocator& memory() { return *allocator_; }
  VkPipelineCache pipelineCache() const;
  // The measured fastest forms of passes on this device (see pass_forms.h), kept
  // beside the pipeline cache, or in memory where that is off.
  PassFormCache& passForms() { return *pass_forms_; }
  bool validationEnabled() const { return validation_; }

  // Whether a call on this device reported VK_ERROR_DEVICE_LOST (see GpuError). Then
  // nothing more runs on it: work submitted later throws a GpuError at once.
  bool lost() const { return lost_.load(); }
  void markLost() { lost_.store(true); }
  // Throws the GpuError for using a lost device, naming `call`.
  void requireNotLost(const char* call) const;
  // In a catch block: rethrows the exception, marking the device lost first if it is
  // a GpuError that says so.
  [[noreturn]] void rethrowNotingLoss();

  // Validation-layer errors seen so far (warnings are only logged).
  std::uint64_t validationErrors() const { return validation_errors_.load(); }

  // Records `record` into a one-off command buffer, submits it and waits.
  void submitAndWait(const std::function<void(VkCommandBuffer)>& record);

  // Describes every physical device of a fresh instance (handles are not kept).
  static std::vector<DeviceCandidate> listDevices();
  // The device request in force: options.device, else SENSABLE_DEVICE, else empty.
  static std::string requestedDevice(const ContextOptions& options);

 private:
  static VKAPI_ATTR VkBool32 VKAPI_CALL onDebugMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                       VkDebugUtilsMessageTypeFlagsEXT type,
                                                       const VkDebugUtilsMessengerCallbackDataEXT* data, void* self);
  void createInstance();
  void createDevice(const std::string& request);

  bool validation_ = false;
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  DeviceCandidate device_info_;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkCommandPool one_off_pool_ = VK_NULL_HANDLE;
  std::unique_ptr<MemoryAllocator> allocator_;
  std::unique_ptr<PipelineCache> pipeline_cache_;
  std::unique_ptr<PassFormCache> pass_forms_;
  std::atomic<std::uint64_t> validation_errors_{0};
  std::atomic<bool> lost_{false};
};

}  // namespace sensable::gpu
