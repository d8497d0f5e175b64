#include "engine/gpu/gpu_error.h"

namespace sensable::gpu {
namespace {

thread_local const GpuWork* t_innermost = nullptr;

std::string describe(GpuError::Kind kind, const std::string& call, const std::string& result, const std::string& work) {
  std::string m = "GPU: " + call + " failed with " + result;
  if (!work.empty()) m += " during " + work;
  if (kind == GpuError::Kind::DeviceLost) m += "; the device was lost: make a new gpu::Context";
  if (kind == GpuError::Kind::OutOfMemory) m += "; out of memory";
  return m;
}

}  // namespace

GpuError::GpuError(Kind kind, std::string call, std::string result, std::string work)
    : Error(describe(kind, call, result, work)), kind_(kind), call_(std::move(call)), result_(std::move(result)), work_(std::move(work)) {}

GpuWork::GpuWork(std::string_view what, std::string_view first, std::string_view last)
    : what_(what), first_(first), last_(last), outer_(t_innermost) {
  t_innermost = this;
}

GpuWork::~GpuWork() { t_innermost = outer_; }

std::string GpuWork::current() {
  if (!t_innermost) return {};
  const GpuWork& w = *t_innermost;
  std::string d(w.what_);
  if (!w.first_.empty()) d.append(" '").append(w.first_).append("'");
  if (!w.last_.empty() && w.last_ != w.first_) d.append(" to '").append(w.last_).append("'");
  return d;
}

}  // namespace sensable::gpu
