#include "bench/bench_util.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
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

LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = std::min(x.size(), y.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  const double d = double(n) * sxx - sx * sx;
  if (n < 2 || !(std::abs(d) > 1e-12 * std::max(1.0, sxx * double(n)))) return {std::nan(""), std::nan("")};
  const double slope = (double(n) * sxy - sx * sy) / d;
  return {(sy - slope * sx) / double(n), slope};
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
