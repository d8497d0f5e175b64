#include "tools/cli_options.h"

#include <cstdio>
#include <exception>

#include "engine/core/error.h"
#include "tools/cli_errors.h"

namespace sensable::tools {

std::pair<int, int> parseSize(const std::string& text, const std::string& option) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w <= 0 || h <= 0)
    throw InputError(option, text, "expected WIDTHxHEIGHT, e.g. 1024x768");
  return {w, h};
}

void addSizesOption(CLI::App* command, std::vector<std::pair<int, int>>& sizes, const std::string& defaults) {
  command
      ->add_option_function<std::vector<std::string>>(
          "--sizes",
          [&sizes](const std::vector<std::string>& texts) {
            sizes.clear();
            for (const auto& text : texts) sizes.push_back(parseSize(text));
          },
          "frame sizes, WIDTHxHEIGHT (default " + defaults + ")")
      ->delimiter(',');
}

void addDeviceOption(CLI::App& command, std::string& device) {
  command.add_option("--device", device, "Vulkan device: index or name substring (also SENSABLE_DEVICE)");
}

void addJsonOption(CLI::App& command, std::string& path) {
  command.add_option("--json", path, "where to write the JSON results")->capture_default_str();
}

void addFrontendBenchOptions(CLI::App& app, bench::FrontendBenchOptions& o) {
  addSizesOption(&app, o.sizes);
  app.add_option("--frames", o.frames, "timed frames per case (median reported)")->capture_default_str()->check(atLeast(1));
  app.add_option("--format", o.format, "input pixel format: i420, bgr8 or gray8")->capture_default_str()->check(oneOf({"i420", "bgr8", "gray8"}));
  app.add_option("--sigma", o.sigma, "Gaussian sigma")->capture_default_str()->check(inRange(0.1, 10));
  app.add_option("--low", o.low, "Canny low threshold")->capture_default_str()->check(inRange(0, 2048));
  app.add_option("--high", o.high, "Canny high threshold")->capture_default_str()->check(inRange(0, 2048));
  app.add_option("--hysteresis-rounds", o.hysteresis_rounds, "upper bound on hysteresis sweep rounds")
      ->capture_default_str()->check(inRange(1, 1000));
  app.add_option("--cv-threads", o.cv_threads, "OpenCV threads (0: all cores)")->capture_default_str()->check(atLeast(0));
  addDeviceOption(app, o.device);
  addJsonOption(app, o.json_path);
  app.add_option("--dot", o.dot_path, "write the front end's compiled frame graph as Graphviz DOT");
  app.add_option("--cube-dir", o.cube_dir, "visp-images-data mbt/cube directory")->capture_default_str();
}

int runGuarded(const char* program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const Error& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", program, e.what());
  }
  return 1;
}

}  // namespace sensable::tools
