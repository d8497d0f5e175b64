#pragma once
// What the benchmark programs share: medians and writing their JSON results.
#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace sensable::bench {

double median(std::vector<double> values);  // 0 for none; the mean of the middle two for an even count

// y = intercept + slope * x by least squares (at least two distinct x; else NaNs).
struct LineFit {
  double intercept = 0, slope = 0;
};
LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y);
// Writes `json` to `path` and says so on stdout; InputError naming --json if it cannot.
void writeJson(const nlohmann::json& json, const std::string& path);

// What every bench names beside its figures, printed first and kept as its JSON's
// "machine": the CPU (model, threads, AVX2, AVX-512) and, for the GPU benches, the
// Vulkan device and its driver (with the Mesa version for lavapipe).
std::string machineLine(const std::string& device = "", const std::string& driver = "");
nlohmann::json machineJson(const std::string& device = "", const std::string& driver = "");

}  // namespace sensable::bench
