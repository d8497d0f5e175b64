#include "bench/bench_util.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "engine/core/error.h"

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

}  // namespace sensable::bench
