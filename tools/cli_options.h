#pragma once
// Command-line options shared by the `sensable` tool and the stand-alone bench programs.
#include <CLI/CLI.hpp>

#include "bench/frontend_bench.h"

namespace sensable::tools {

// --device (index or name substring) and --json (where results go): every GPU
// command and every bench has them, worded the same.
void addDeviceOption(CLI::App& command, std::string& device);
void addJsonOption(CLI::App& command, std::string& path);
// --sizes WIDTHxHEIGHT,... for the benchmarks that run at several frame sizes.
void addSizesOption(CLI::App* command, std::vector<std::pair<int, int>>& sizes, const std::string& defaults = "640x480 1024x768");
void addFrontendBenchOptions(CLI::App& app, bench::FrontendBenchOptions& options);
// WIDTHxHEIGHT; InputError naming `option` otherwise.
std::pair<int, int> parseSize(const std::string& text, const std::string& option = "--sizes");

// Runs `body`, turning library errors into one line on stderr and exit code 1.
int runGuarded(const char* program, const std::function<int()>& body);

}  // namespace sensable::tools
