#pragma once
// GPU timestamp queries, converted to nanoseconds with the device's timestamp period.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <optional>
#include <vector>

namespace sensable::gpu {

class Context;

class TimestampPool {
 public:
  TimestampPool(Context& context, std::uint32_t count);
  ~TimestampPool();
  TimestampPool(const TimestampPool&) = delete;
  TimestampPool& operator=(const TimestampPool&) = delete;

  bool supported() const { return supported_; }
  std::uint32_t capacity() const { return count_; }
  void reset(VkCommandBuffer cmd, std::uint32_t used);
  void write(VkCommandBuffer cmd, std::uint32_t index, VkPipelineStageFlags2 stage);
  // Nanosecond values of queries [first, first + count), once the commands have
  // completed. Empty when timestamps are unsupported.
  std::vector<double> readNanoseconds(std::uint32_t first, std::uint32_t count) const;

 private:
  VkDevice device_;
  VkQueryPool pool_ = VK_NULL_HANDLE;
  std::uint32_t count_;
  bool supported_;
  double period_ns_;
  std::uint64_t valid_mask_;
};

}  // namespace sensable::gpu
