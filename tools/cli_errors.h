#pragma once
// One place where a bad command line becomes one line and exit status 2:
//   sensable: error: --frames: abc: expected an integer
// CLI11's own conversion and validation errors, and InputErrors thrown by option
// callbacks, all end here; nothing escapes main. The validators below word their
// refusals as "VALUE: expected ...", which the line completes with the option.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace sensable::tools {

constexpr int kUsageError = 2;

// Parses the command line. Returns -1 to go on; otherwise the exit status, with what
// to say printed: 0 after --help, kUsageError after a bad command line.
int parseCommandLine(CLI::App& app, int argc, const char* const* argv, const char* program);

// Validators with the wording above.
CLI::Validator atLeast(double lowest);                  // a number >= lowest
CLI::Validator inRange(double lowest, double highest);  // a number in [lowest, highest]
CLI::Validator positive();                              // a number > 0
CLI::Validator oneOf(std::vector<std::string> choices);
CLI::Validator existingFile();
CLI::Validator frameSize();  // WIDTHxHEIGHT, as parseSize reads it

}  // namespace sensable::tools
