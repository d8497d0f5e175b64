#pragma once
// Error types shared by every layer. Messages name the source (file, device, pass),
// the field at fault and what was expected, so the CLI can print one clear line.
#include <stdexcept>
#include <string>
#include <string_view>

namespace sensable {

// Any failure reported by the library.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad input from a user: a file, a configuration field, a frame of the wrong size.
class InputError : public Error {
 public:
  InputError(std::string_view source, std::string_view field, std::string_view problem)
      : Error(std::string(source) + ": " + std::string(field) + ": " + std::string(problem)) {}

 protected:
  explicit InputError(const std::string& message) : Error(message) {}
};

// A malformed file, as "file:line: problem" (line 0, left out, where the format has
// no lines or the problem has no place).
class ParseError : public InputError {
 public:
  ParseError(const std::string& file, int line, std::string_view problem);
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

}  // namespace sensable
