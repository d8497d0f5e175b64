#include "engine/core/host_info.h"

#include <sched.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

namespace sensable {
namespace {

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  const auto last = s.find_last_not_of(" \t");
  return first == std::string::npos ? "" : s.substr(first, last - first + 1);
}

HostInfo readHostInfo() {
  HostInfo h;
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  bool have_model = false, have_flags = false;
  while ((!have_model || !have_flags) && std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = trimmed(line.substr(0, colon)), value = trimmed(line.substr(colon + 1));
    if (key == "model name" && !have_model) h.cpu_model = value, have_model = true;
    if (key == "flags" && !have_flags) {
      std::istringstream flags(value);
      for (std::string f; flags >> f;) {
        h.avx2 = h.avx2 || f == "avx2";
        h.avx512 = h.avx512 || f == "avx512f";
      }
      have_flags = true;
    }
  }
  if (h.cpu_model.empty()) h.cpu_model = "unknown CPU";
  cpu_set_t set;
  h.threads = sched_getaffinity(0, sizeof set, &set) == 0 ? unsigned(CPU_COUNT(&set)) : std::thread::hardware_concurrency();
  return h;
}

}  // namespace

std::string HostInfo::describe() const {
  return cpu_model + ", " + std::to_string(threads) + (threads == 1 ? " thread" : " threads") + (avx2 ? ", AVX2" : ", no AVX2") +
         (avx512 ? ", AVX-512" : ", no AVX-512");
}

const HostInfo& hostInfo() {
  static const HostInfo info = readHostInfo();
  return info;
}

std::size_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages_total = 0, pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return 0;
  return pages_resident * std::size_t(::sysconf(_SC_PAGESIZE));
}

}  // namespace sensable
