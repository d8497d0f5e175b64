#pragma once
// The parsers under fuzzing, by target name: one entry per file format a user hands
// the library. tests/fuzz/fuzz_main.cpp makes each a libFuzzer target, and the test
// suite replays the seeds and every input a fuzzer once broke a parser with
// (tests/test_fuzz_inputs.cpp), through the same entries.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sensable::fuzz {

enum class Outcome { Parsed, Refused };

// The bytes as the target's file (written under TMPDIR where the parser reads files),
// parsed. A refusal - an InputError, naming the file and field - is the right answer
// to bad bytes; any other exception escaping is a defect and is let through.
// `detail`, if given, gets the refusal's message.
Outcome parseAs(std::string_view target, std::span<const std::uint8_t> bytes, std::string* detail = nullptr);

// Every target's name, as tools/fuzz.sh and the seed folders (tests/fuzz/seeds/NAME) use it.
const std::vector<std::string>& targetNames();

}  // namespace sensable::fuzz
