#pragma once
// The machine a figure was measured on: the CPU's model name and vector extensions.
// Speed differs by CPU (texel fetches become gathers, slow on AMD Zen), so every
// report names it beside the Vulkan driver.
#include <cstddef>
#include <string>

namespace sensable {

struct HostInfo {
  std::string cpu_model;  // /proc/cpuinfo's "model name", or "unknown CPU"
  unsigned threads = 0;   // hardware threads this process may use
  bool avx2 = false, avx512 = false;

  // "AMD EPYC 7B13, 2 threads, AVX2, AVX-512"
  std::string describe() const;
};

// Read once per process.
const HostInfo& hostInfo();

// This process's resident memory now, in bytes (/proc/self/statm; 0 where unreadable).
std::size_t residentBytes();

}  // namespace sensable
