#pragma once
// What the benchmark programs share: medians and writing their JSON results.
#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace sensable::bench {

double median(std::vector<double> values);  // 0 for none; the mean of the middle two for an even count
// Writes `json` to `path` and says so on stdout; InputError naming --json if it cannot.
void writeJson(const nlohmann::json& json, const std::string& path);

}  // namespace sensable::bench
