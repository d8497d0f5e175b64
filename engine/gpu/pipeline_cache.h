#pragma once
// A VkPipelineCache persisted on disk per device, so shader compilation (slow on
// lavapipe, where it is LLVM JIT) happens once per driver version, not once per run.
#include <vulkan/vulkan.h>

#include <filesystem>
#include <string>

namespace sensable::gpu {

class Context;

class PipelineCache {
 public:
  // `dir` empty: $XDG_CACHE_HOME/sensable or ~/.cache/sensable; "off": memory only.
  PipelineCache(const Context& context, const std::string& dir);
  ~PipelineCache();
  PipelineCache(const PipelineCache&) = delete;
  PipelineCache& operator=(const PipelineCache&) = delete;

  VkPipelineCache handle() const { return cache_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  VkDevice device_;
  VkPipelineCache cache_ = VK_NULL_HANDLE;
  std::filesystem::path path_;  // empty when not persisted
};

}  // namespace sensable::gpu
