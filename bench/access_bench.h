#pragma once
// `sensable bench access`: the cost of the memory access forms the image passes can
// take on this device. Three passes make the same stores and arithmetic: one from no
// loads, one loading through a uniform texel buffer (texel fetch), one through a
// storage buffer. Lavapipe's choice between the last two decided how every pass
// reads (docs/architecture.md, "Performance on lavapipe"); this measures it again
// on any driver and CPU.
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace sensable::gpu {
class Context;
}

namespace sensable::bench {

enum class AccessForm { NoLoads, TexelFetch, StorageLoad };
inline constexpr AccessForm kAccessForms[] = {AccessForm::NoLoads, AccessForm::TexelFetch, AccessForm::StorageLoad};
const char* accessFormName(AccessForm form);

// The three probe passes over `count` output vec4s, each its own frame graph. Output
// i is the sum of source vec4s i to i + kTaps - 1 (with no loads, of vec4(i + k)).
class AccessProbe {
 public:
  static constexpr int kTaps = 5;
  // `source` holds 4 * (count + kTaps - 1) floats; count is 1 to kMaxAccessCount.
  AccessProbe(gpu::Context& context, std::size_t count, std::span<const float> source);
  ~AccessProbe();
  AccessProbe(const AccessProbe&) = delete;
  AccessProbe& operator=(const AccessProbe&) = delete;

  // Runs one form's pass and waits; returns its GPU time in ms (0 without timestamps).
  double run(AccessForm form);
  std::vector<float> result(AccessForm form) const;  // 4 * count floats
  std::size_t count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

inline constexpr std::size_t kMaxAccessCount = std::size_t{1} << 26;  // 1 GiB of outputs

struct AccessBenchOptions {
  std::size_t count = 1280 * 960 / 4;  // one float layer of SIFT's doubled first octave at 640x480
  int frames = 50;
  std::string device;
  std::string json_path = "access_bench.json";
};

int runAccessBench(const AccessBenchOptions& options);

}  // namespace sensable::bench
