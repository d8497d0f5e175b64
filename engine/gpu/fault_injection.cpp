#include "engine/gpu/fault_injection.h"

#include <mutex>
#include <string>

namespace sensable::gpu::fault {
namespace {

struct Armed {
  std::string function;
  int remaining = 0;  // matching calls left before the fault fires; 0: none armed
  VkResult result = VK_SUCCESS;
};

std::mutex g_mutex;
Armed g_armed;

// "vkQueueSubmit(queue, 1, &info, fence)" -> "vkQueueSubmit"
std::string_view functionOf(std::string_view expression) { return expression.substr(0, expression.find('(')); }

}  // namespace

void inject(std::string_view function, int nth, VkResult result) {
  const std::lock_guard lock(g_mutex);
  g_armed = {std::string(function), nth < 1 ? 1 : nth, result};
}

void clear() {
  const std::lock_guard lock(g_mutex);
  g_armed = {};
}

bool pending() {
  const std::lock_guard lock(g_mutex);
  return g_armed.remaining > 0;
}

VkResult take(const char* expression) {
  const std::lock_guard lock(g_mutex);
  if (g_armed.remaining == 0 || functionOf(expression) != g_armed.function) return VK_SUCCESS;
  if (--g_armed.remaining > 0) return VK_SUCCESS;
  return g_armed.result;
}

}  // namespace sensable::gpu::fault
