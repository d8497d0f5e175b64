// Stand-alone form of `sensable bench frontend`.
#include <spdlog/spdlog.h>

#include "tools/cli_errors.h"
#include "tools/cli_options.h"

int main(int argc, char** argv) {
  spdlog::set_level(spdlog::level::warn);
  CLI::App app{"GPU image front end against the OpenCV CPU pipeline"};
  sensable::bench::FrontendBenchOptions options;
  sensable::tools::addFrontendBenchOptions(app, options);
  if (const int status = sensable::tools::parseCommandLine(app, argc, argv, "bench_frontend"); status >= 0) return status;
  return sensable::tools::runGuarded("bench_frontend", [&] { return sensable::bench::runFrontendBench(options); });
}
