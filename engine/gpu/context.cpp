#include "engine/gpu/context.h"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <cstring>

#include "engine/core/host_info.h"
#include "engine/gpu/pass_forms.h"
#include "engine/gpu/pipeline_cache.h"
#include "engine/gpu/vk_check.h"

namespace sensable::gpu {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool envFlag(const char* name) {
  const char* v = std::getenv(name);
  return v && (std::strcmp(v, "1") == 0 || std::strcmp(v, "true") == 0 || std::strcmp(v, "on") == 0);
}

// What a measured pass form depends on: the device, the driver's build (lavapipe's
// pipeline-cache UUID changes with it) and, for CPU implementations, the CPU.
std::string formSignature(const DeviceCandidate& device) {
  VkPhysicalDeviceProperties props{};
  vkGetPhysicalDeviceProperties(device.handle, &props);
  std::string uuid;
  for (const std::uint8_t byte : props.pipelineCacheUUID) uuid += "0123456789abcdef"[byte >> 4], uuid += "0123456789abcdef"[byte & 15];
  return device.name + "; " + device.driver + "; " + uuid + "; " + hostInfo().describe();
}

bool layerAvailable(const char* name) {
  std::uint32_t count = 0;
  vkEnumerateInstanceLayerProperties(&count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  vkEnumerateInstanceLayerProperties(&count, layers.data());
  for (const auto& layer : layers)
    if (std::strcmp(layer.layerName, name) == 0) return true;
  return false;
}

VkInstance makeInstance(bool validation, VkDebugUtilsMessengerCreateInfoEXT* messenger_info) {
  VkApplicationInfo app{};
  app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
  app.pApplicationName = "sensable";
  app.pEngineName = "sensable";
  app.apiVersion = VK_API_VERSION_1_3;

  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{};
  features.sType = VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT;
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = enables;

  VkInstanceCreateInfo info{};

  info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
  info.pApplicationInfo = &app;
  if (validation) {
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    features.pNext = messenger_info;  // also reports problems during instance creation
    info.pNext = &features;
  }
  info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  VkInstance instance = VK_NULL_HANDLE;
  const VkResult r = vkCreateInstance(&info, nullptr, &instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
    throw Error("no Vulkan 1.3 driver found: install mesa-vulkan-drivers (lavapipe) or a GPU driver");
  SENSABLE_VK_CHECK(r);
  return instance;
}

}  // namespace

VKAPI_ATTR VkBool32 VKAPI_CALL Context::onDebugMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                       VkDebugUtilsMessageTypeFlagsEXT,
                                                       const VkDebugUtilsMessengerCallbackDataEXT* data, void* self) {
  const char* id = data->pMessageIdName ? data->pMessageIdName : "";
  if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
    static_cast<Context*>(self)->validation_errors_.fetch_add(1);
    spdlog::error("vulkan validation [{}]: {}", id, data->pMessage);
  } else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    spdlog::warn("vulkan validation [{}]: {}", id, data->pMessage);
  } else {
    spdlog::debug("vulkan [{}]: {}", id, data->pMessage);
  }
  return VK_FALSE;
}

Context::Context(const ContextOptions& options) {
  validation_ = options.validation || envFlag("SENSABLE_VALIDATION");
  if (validation_ && !layerAvailable(kValidationLayer))
    throw Error("validation requested but VK_LAYER_KHRONOS_validation is not installed "
                "(apt install vulkan-validationlayers)");
  createInstance();
  createDevice(requestedDevice(options));
  allocator_ = std::make_unique<MemoryAllocator>(device_info_.handle, device_);
  pipeline_cache_ = std::make_unique<PipelineCache>(*this, options.pipeline_cache_dir);
  std::filesystem::path forms_file;
  if (const auto& cache = pipeline_cache_->path(); !cache.empty())  // pipelines-V-D.bin -> pass-forms-V-D.json
    forms_file = cache.parent_path() / ("pass-forms" + cache.stem().string().substr(std::string("pipelines").size()) + ".json");
  pass_forms_ = std::make_unique<PassFormCache>(forms_file, formSignature(device_info_));

  VkCommandPoolCreateInfo pool{};

  pool.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
  pool.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  pool.queueFamilyIndex = device_info_.queue_family;
  SENSABLE_VK_CHECK(vkCreateCommandPool(device_, &pool, nullptr, &one_off_pool_));
  spdlog::info("vulkan device: {} ({}, {})", device_info_.name, deviceTypeName(device_info_.type), device_info_.driver);
}

Context::~Context() {
  if (device_) vkDeviceWaitIdle(device_);
  pipeline_cache_.reset();
  pass_forms_.reset();
  allocator_.reset();
  if (one_off_pool_) vkDestroyCommandPool(device_, one_off_pool_, nullptr);
  if (device_) vkDestroyDevice(device_, nullptr);
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
}

VkPipelineCache Context::pipelineCache() const { return pipeline_cache_->handle(); }

void Context::createInstance() {
  VkDebugUtilsMessengerCreateInfoEXT messenger{};
  messenger.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
  messenger.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT |
                              VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT;
  messenger.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                          VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger.pfnUserCallback = &Context::onDebugMessage;
  messenger.pUserData = this;
  instance_ = makeInstance(validation_, &messenger);
  if (validation_) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (!create) throw Error("VK_EXT_debug_utils is missing although the validation layer is enabled");
    SENSABLE_VK_CHECK(create(instance_, &messenger, nullptr, &messenger_));
  }
}

void Context::createDevice(const std::string& request) {
  const auto candidates = describeDevices(instance_);
  device_info_ = candidates[chooseDevice(candidates, request)];

  VkPhysicalDeviceVulkan13Features f13{};

  f13.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES;
  f13.synchronization2 = VK_TRUE;
  f13.dynamicRendering = VK_TRUE;
  VkPhysicalDeviceVulkan12Features f12{};
  f12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
  f12.pNext = &f13;
  f12.hostQueryReset = VK_TRUE;
  VkPhysicalDeviceFeatures2 features{};
  features.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
  features.pNext = &f12;

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue{};
  queue.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
  queue.queueFamilyIndex = device_info_.queue_family;
  queue.queueCount = 1;
  queue.pQueuePriorities = &priority;

  VkDeviceCreateInfo info{};

  info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;

  info.pNext = &features;
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queue;
  SENSABLE_VK_CHECK(vkCreateDevice(device_info_.handle, &info, nullptr, &device_));
  vkGetDeviceQueue(device_, device_info_.queue_family, 0, &queue_);
}

void Context::requireNotLost(const char* call) const {
  if (lost()) throw GpuError(GpuError::Kind::DeviceLost, call, "VK_ERROR_DEVICE_LOST", "work on a device lost earlier");
}

void Context::rethrowNotingLoss() {
  try {
    throw;
  } catch (const GpuError& e) {
    if (e.kind() == GpuError::Kind::DeviceLost) markLost();
    throw;
  }
}

void Context::submitAndWait(const std::function<void(VkCommandBuffer)>& record) {
  requireNotLost("Context::submitAndWait");
  VkCommandBufferAllocateInfo alloc{};
  alloc.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
  alloc.commandPool = one_off_pool_;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  SENSABLE_VK_CHECK(vkAllocateCommandBuffers(device_, &alloc, &cmd));
  VkFence fence = VK_NULL_HANDLE;
  try {
    VkCommandBufferBeginInfo begin{};
    begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    SENSABLE_VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
    record(cmd);
    SENSABLE_VK_CHECK(vkEndCommandBuffer(cmd));
    VkFenceCreateInfo fence_info{};
    fence_info.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    SENSABLE_VK_CHECK(vkCreateFence(device_, &fence_info, nullptr, &fence));
    VkSubmitInfo submit{};
    submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    SENSABLE_VK_CHECK(vkQueueSubmit(queue_, 1, &submit, fence));
    SENSABLE_VK_CHECK(vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX));
  } catch (...) {
    if (fence) vkDestroyFence(device_, fence, nullptr);
    vkFreeCommandBuffers(device_, one_off_pool_, 1, &cmd);
    rethrowNotingLoss();
  }
  vkDestroyFence(device_, fence, nullptr);
  vkFreeCommandBuffers(device_, one_off_pool_, 1, &cmd);
}

std::vector<DeviceCandidate> Context::listDevices() {
  VkInstance instance = makeInstance(false, nullptr);
  std::vector<DeviceCandidate> candidates = describeDevices(instance);
  vkDestroyInstance(instance, nullptr);
  for (auto& c : candidates) c.handle = VK_NULL_HANDLE;  // the instance is gone
  return candidates;
}

std::string Context::requestedDevice(const ContextOptions& options) {
  if (!options.device.empty()) return options.device;
  const char* env = std::getenv("SENSABLE_DEVICE");
  return env ? env : "";
}

}  // namespace sensable::gpu
