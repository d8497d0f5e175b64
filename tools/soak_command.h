#pragma once
// `sensable bench soak` (bench/soak_bench.h): the soak, then its samples as a PNG plot.
#include <string>

#include "bench/soak_bench.h"

namespace CLI {
class App;
}

namespace sensable::tools {

struct SoakCommandOptions {
  bench::SoakOptions soak;
  std::string plot_path = "soak.png";
};

void addSoakOptions(CLI::App& command, SoakCommandOptions& options);
// 0 when every phase stayed within its limits, 1 when one grew.
int runSoakCommand(const SoakCommandOptions& options);

}  // namespace sensable::tools
