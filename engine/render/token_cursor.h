#pragma once
// What the text model loaders (.cao, .wrl) share: tokens with their line numbers, a
// cursor that reports errors at the current line, and strict number parsing.
#include <optional>
#include <string>
#include <vector>

#include "engine/core/error.h"

namespace sensable::render {

struct Token {
  std::string text;
  int line = 0;
  bool quoted = false;
};

// The whole text as a finite number, or nothing ("1.5x", "nan" and "" are not numbers).
std::optional<double> parseNumber(const std::string& text);
std::optional<long> parseInteger(const std::string& text);

class TokenCursor {
 public:
  TokenCursor(std::string path, std::vector<Token> tokens) : path_(std::move(path)), tokens_(std::move(tokens)) {}

  bool atEnd() const { return next_ >= tokens_.size(); }
  const Token& peek() const { return tokens_[next_]; }
  // The current token's line (the last one's at the end).
  int line() const { return atEnd() ? (tokens_.empty() ? 1 : tokens_.back().line) : peek().line; }
  [[noreturn]] void fail(const std::string& problem) const { throw ParseError(path_, line(), problem); }
  [[noreturn]] void failAt(const Token& t, const std::string& problem) const { throw ParseError(path_, t.line, problem); }
  const Token& take(const char* what) {
    if (atEnd()) fail(std::string("file ends where ") + what + " was expected");
    return tokens_[next_++];
  }
  const Token& previous() const { return tokens_[next_ - 1]; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<Token> tokens_;
  std::size_t next_ = 0;
};

}  // namespace sensable::render
