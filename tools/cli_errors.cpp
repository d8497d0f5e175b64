#include "tools/cli_errors.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "engine/core/error.h"
#include "tools/cli_options.h"

namespace sensable::tools {
namespace {

// Whole numbers in full (67108864, not 6.71089e+07), others as the stream writes them.
std::string number(double v) {
  std::ostringstream out;
  if (v == std::floor(v) && std::abs(v) < 1e15) out << static_cast<long long>(v);
  else out << v;
  return out.str();
}

// The number `text` holds in full, or NaN. Infinities are refused with it: no
// option here means "without end" by one.
double parsed(const std::string& text) {
  std::size_t used = 0;
  try {
    const double v = std::stod(text, &used);
    return used == text.size() ? v : std::nan("");
  } catch (const std::exception&) {
    return std::nan("");
  }
}

CLI::Validator numberWhere(const std::function<bool(double)>& ok, const std::string& expected) {
  return CLI::Validator(
      [ok, expected](std::string& text) -> std::string {
        const double v = parsed(text);
        return std::isfinite(v) && ok(v) ? "" : text + ": expected " + expected;
      },
      expected);
}

// The option of `app` or of a subcommand that answers to `name`.
const CLI::Option* findOption(const CLI::App& app, const std::string& name) {
  for (const CLI::Option* o : app.get_options())
    if (o->get_name() == name || o->check_name(name)) return o;
  for (const CLI::App* sub : app.get_subcommands({}))
    if (const CLI::Option* o = findOption(*sub, name)) return o;
  return nullptr;
}

std::string expectedOfType(const CLI::Option* o) {
  if (!o) return "another value";
  const std::string type = o->get_type_name();
  if (type.rfind("INT", 0) == 0) return "an integer";
  if (type.rfind("UINT", 0) == 0) return "a non-negative integer";
  if (type.rfind("FLOAT", 0) == 0) return "a number";
  if (type.rfind("BOOLEAN", 0) == 0) return "true or false";
  return "a value of type " + type;
}

// CLI11's failed conversion ("Could not convert: NAME = VALUE") reworded as
// NAME: VALUE: what was expected; its other errors as they are. Our validators word
// their own refusals.
std::string reworded(const CLI::ParseError& e, const CLI::App& app) {
  const std::string what = e.what();
  const std::string convert = "Could not convert: ";
  if (what.rfind(convert, 0) == 0) {
    const std::string rest = what.substr(convert.size());
    const auto eq = rest.find(" = ");
    if (eq != std::string::npos) {
      const std::string name = rest.substr(0, eq);
      return name + ": " + rest.substr(eq + 3) + ": expected " + expectedOfType(findOption(app, name));
    }
  }
  return what;
}

}  // namespace

int parseCommandLine(CLI::App& app, int argc, const char* const* argv, const char* program) {
  try {
    app.parse(argc, argv);
    return -1;
  } catch (const CLI::Success& e) {  // --help, --help-all, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, reworded(e, app).c_str());
  } catch (const Error& e) {  // thrown by an option's callback
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
  }
  return kUsageError;
}

CLI::Validator atLeast(double lowest) { return numberWhere([lowest](double v) { return v >= lowest; }, "a number of at least " + number(lowest)); }

CLI::Validator inRange(double lowest, double highest) {
  return numberWhere([=](double v) { return v >= lowest && v <= highest; }, "a number from " + number(lowest) + " to " + number(highest));
}

CLI::Validator positive() { return numberWhere([](double v) { return v > 0; }, "a positive number"); }

CLI::Validator oneOf(std::vector<std::string> choices) {
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i) list += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  return CLI::Validator(
      [choices, list](std::string& text) -> std::string {
        for (const auto& c : choices)
          if (c == text) return "";
        return text + ": expected " + list;
      },
      list);
}

CLI::Validator existingFile() {
  return CLI::Validator(
      [](std::string& path) -> std::string {
        const std::string problem = CLI::ExistingFile(path);
        return problem.empty() ? "" : path + ": expected an existing file";
      },
      "FILE");
}

CLI::Validator frameSize() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          parseSize(text);
          return "";
        } catch (const InputError&) {
          return text + ": expected WIDTHxHEIGHT, e.g. 1024x768";
        }
      },
      "WIDTHxHEIGHT");
}

}  // namespace sensable::tools
