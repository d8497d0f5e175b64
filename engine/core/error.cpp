#include "engine/core/error.h"

namespace sensable {
namespace {

std::string located(const std::string& file, int line, std::string_view problem) {
  std::string message = file;
  if (line > 0) message.append(":").append(std::to_string(line));
  message.append(": ").append(problem);
  return message;
}

}  // namespace

ParseError::ParseError(const std::string& file, int line, std::string_view problem)
    : InputError(located(file, line, problem)), file_(file), line_(line) {}

}  // namespace sensable
