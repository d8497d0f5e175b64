// Stand-alone form of `sensable bench frontend`.
#include <spdlog/spdlog.h>

#include "tools/cli_options.h"

int main(int argc, char** argv) {
  spdlog::set_level(spdlog::level::warn);
  CLI::App app{"GPU image front end against the OpenCV CPU pipeline"};
  sensable::bench::FrontendBenchOptions options;
  sensable::tools::addFrontendBenchOptions(app, options);
  CLI11_PARSE(app, argc, argv);
  return sensable::tools::runGuarded("bench_frontend", [&] { return sensable::bench::runFrontendBench(options); });
}
