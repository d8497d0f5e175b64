#include "bench/bench_util.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "engine/core/error.h"
#include "engine/core/host_info.h"

namespace sensable::bench {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void writeJson(const nlohmann::json& json, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "--json", "cannot be written");
  out << json.dump(2) << "\n";
  std::printf("wrote %s\n", path.c_str());
}

std::string machineLine(const std::string& device, const std::string& driver) {
  std::string line = "CPU: " + hostInfo().describe();
  if (!device.empty()) line += "; Vulkan device: " + device + " (" + driver + ")";
  return line;
}

nlohmann::json machineJson(const std::string& device, const std::string& driver) {
  const HostInfo& h = hostInfo();
  nlohmann::json j = {{"cpu", h.cpu_model}, {"threads", h.threads}, {"avx2", h.avx2}, {"avx512", h.avx512}};
  if (!device.empty()) j["device"] = device, j["driver"] = driver;
  return j;
}

}  // namespace sensable::bench
