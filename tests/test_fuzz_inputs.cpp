// The fuzzers' inputs, replayed through the same parser entries (tests/fuzz/fuzz_parsers.h):
// every seed must parse, and every input a fuzzer once broke a parser with
// (tests/fuzz/regressions/TARGET) must now be parsed or refused with an InputError.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "tests/fuzz/fuzz_parsers.h"

namespace fs = std::filesystem;
using sensable::fuzz::Outcome;

namespace {

std::vector<std::uint8_t> bytesOf(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The files under tests/fuzz/FOLDER/TARGET, for every target.
std::vector<std::pair<std::string, fs::path>> inputs(const std::string& folder) {
  std::vector<std::pair<std::string, fs::path>> found;
  for (const std::string& target : sensable::fuzz::targetNames()) {
    const fs::path dir = fs::path(SENSABLE_SOURCE_DIR) / "tests/fuzz" / folder / target;
    if (!fs::exists(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) found.emplace_back(target, entry.path());
  }
  return found;
}

}  // namespace

TEST_CASE("every fuzzing seed parses with its target's parser", "[fuzz][inputs]") {
  const auto seeds = inputs("seeds");
  REQUIRE(seeds.size() >= 9);
  for (const auto& [target, path] : seeds) {
    INFO(target << ": " << path.string());
    std::string refusal;
    const Outcome outcome = sensable::fuzz::parseAs(target, bytesOf(path), &refusal);
    INFO(refusal);
    CHECK(outcome == Outcome::Parsed);
  }
}

TEST_CASE("inputs that once broke a parser are refused with a clear error", "[fuzz][inputs]") {
  const auto found = inputs("regressions");
  REQUIRE(found.size() >= 3);
  for (const auto& [target, path] : found) {
    INFO(target << ": " << path.string());
    const std::vector<std::uint8_t> bytes = bytesOf(path);
    std::string refusal;
    Outcome outcome = Outcome::Parsed;
    CHECK_NOTHROW(outcome = sensable::fuzz::parseAs(target, bytes, &refusal));
    // Each of them is bad input, refused with a message.
    CHECK(outcome == Outcome::Refused);
    CHECK_FALSE(refusal.empty());
  }
}

TEST_CASE("an unknown fuzz target is refused by name", "[fuzz][inputs]") {
  CHECK_THROWS_WITH(sensable::fuzz::parseAs("jpeg", {}), Catch::Contains("'jpeg' is not a parser under fuzzing"));
}
