#include "engine/gpu/pipeline_cache.h"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>


#include "engine/core/atomic_file.h"
#include "engine/core/cache_dir.h"
#include "engine/gpu/context.h"
#include "engine/gpu/vk_check.h"

namespace sensable::gpu {
namespace {

// The data is only reused if its header names this exact device and driver build.
bool headerMatches(const std::vector<char>& data, const VkPhysicalDeviceProperties& props) {
  if (data.size() < 16 + VK_UUID_SIZE) return false;
  std::uint32_t vendor = 0, device = 0;
  std::memcpy(&vendor, data.data() + 8, 4);
  std::memcpy(&device, data.data() + 12, 4);
  return vendor == props.vendorID && device == props.deviceID &&
         std::memcmp(data.data() + 16, props.pipelineCacheUUID, VK_UUID_SIZE) == 0;
}

}  // namespace

PipelineCache::PipelineCache(const Context& context, const std::string& dir) : device_(context.device()) {
  VkPhysicalDeviceProperties props{};
  vkGetPhysicalDeviceProperties(context.physicalDevice(), &props);
  if (dir != "off") {
    const std::filesystem::path base = dir.empty() ? cacheRoot() : std::filesystem::path(dir);
    if (!base.empty()) path_ = base / (std::string("pipelines-") + std::to_string(props.vendorID) + "-" +
                                       std::to_string(props.deviceID) + ".bin");
  }
  std::vector<char> data;
  if (!path_.empty()) {
    std::ifstream in(path_, std::ios::binary);
    if (in) data.assign(std::istreambuf_iterator<char>(in), {});
    if (!data.empty() && !headerMatches(data, props)) {
      spdlog::debug("pipeline cache {} is for another driver; starting afresh", path_.string());
      data.clear();
    }
  }
  VkPipelineCacheCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO;
  info.initialDataSize = data.size();
  info.pInitialData = data.empty() ? nullptr : data.data();
  SENSABLE_VK_CHECK(vkCreatePipelineCache(device_, &info, nullptr, &cache_));
}

PipelineCache::~PipelineCache() {
  if (!path_.empty()) {
    std::size_t size = 0;
    if (vkGetPipelineCacheData(device_, cache_, &size, nullptr) == VK_SUCCESS && size > 0) {
      std::vector<char> data(size);
      if (vkGetPipelineCacheData(device_, cache_, &size, data.data()) == VK_SUCCESS) {
        // Never a torn cache, even if the process dies while writing.
        if (!writeFileAtomically(path_, std::string_view(data.data(), size)))
          spdlog::debug("could not save pipeline cache {}", path_.string());
      }
    }
  }
  vkDestroyPipelineCache(device_, cache_, nullptr);
}

}  // namespace sensable::gpu
