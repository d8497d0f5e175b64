#include "engine/gpu/timestamps.h"

#include "engine/gpu/context.h"
#include "engine/gpu/vk_check.h"

namespace sensable::gpu {

TimestampPool::TimestampPool(Context& context, std::uint32_t count)
    : device_(context.device()), count_(count), period_ns_(context.limits().timestampPeriod) {
  std::uint32_t families = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(context.physicalDevice(), &families, nullptr);
  std::vector<VkQueueFamilyProperties> props(families);
  vkGetPhysicalDeviceQueueFamilyProperties(context.physicalDevice(), &families, props.data());
  const std::uint32_t bits = props[context.queueFamily()].timestampValidBits;
  supported_ = bits > 0 && count > 0;
  valid_mask_ = bits >= 64 ? ~0ull : ((1ull << bits) - 1);
  if (!supported_) return;
  VkQueryPoolCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
  info.queryType = VK_QUERY_TYPE_TIMESTAMP;
  info.queryCount = count;
  SENSABLE_VK_CHECK(vkCreateQueryPool(device_, &info, nullptr, &pool_));
  vkResetQueryPool(device_, pool_, 0, count);
}

TimestampPool::~TimestampPool() {
  if (pool_) vkDestroyQueryPool(device_, pool_, nullptr);
}

void TimestampPool::reset(VkCommandBuffer cmd, std::uint32_t used) {
  if (supported_ && used) vkCmdResetQueryPool(cmd, pool_, 0, used);
}

void TimestampPool::write(VkCommandBuffer cmd, std::uint32_t index, VkPipelineStageFlags2 stage) {
  if (supported_) vkCmdWriteTimestamp2(cmd, stage, pool_, index);
}

std::vector<double> TimestampPool::readNanoseconds(std::uint32_t first, std::uint32_t count) const {
  if (!supported_ || count == 0) return {};
  std::vector<std::uint64_t> raw(count);
  SENSABLE_VK_CHECK(vkGetQueryPoolResults(device_, pool_, first, count, count * sizeof(std::uint64_t), raw.data(),
                                          sizeof(std::uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  std::vector<double> ns(count);
  for (std::uint32_t i = 0; i < count; ++i) ns[i] = static_cast<double>(raw[i] & valid_mask_) * period_ns_;
  return ns;
}

}  // namespace sensable::gpu
