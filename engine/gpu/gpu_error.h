#pragma once
// A failed GPU call: which Vulkan call, its result, and the work it served (the frame
// graph's pass names, or what else was under way on this thread). Free of Vulkan
// headers, so that robot software can catch it without them.
//
// After kind() == DeviceLost the Context is lost for good: every later use of it or
// of anything made on it throws again. Drop them and make a new Context; the device
// itself is usually back by then (a driver reset, a hung shader killed).
#include <string>
#include <string_view>

#include "engine/core/error.h"

namespace sensable::gpu {

class GpuError : public Error {
 public:
  enum class Kind { DeviceLost, OutOfMemory, Other };
  GpuError(Kind kind, std::string call, std::string result, std::string work);

  Kind kind() const { return kind_; }
  const std::string& call() const { return call_; }      // "vkQueueSubmit"
  const std::string& result() const { return result_; }  // "VK_ERROR_DEVICE_LOST"
  const std::string& work() const { return work_; }      // "frame graph passes edge_search, ..."

 private:
  Kind kind_;
  std::string call_, result_, work_;
};

// Names the GPU work under way on this thread while it lives, for the GpuErrors
// raised meanwhile: `what`, then the pass `first` (to `last`). Scopes nest; the
// innermost names the work. Nothing is copied: the names must outlive the scope.
class GpuWork {
 public:
  explicit GpuWork(std::string_view what, std::string_view first = {}, std::string_view last = {});
  ~GpuWork();
  GpuWork(const GpuWork&) = delete;
  GpuWork& operator=(const GpuWork&) = delete;
  static std::string current();  // empty when none

 private:
  std::string_view what_, first_, last_;
  const GpuWork* outer_;
};

}  // namespace sensable::gpu
