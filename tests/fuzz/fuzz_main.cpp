// One libFuzzer target: the parser SENSABLE_FUZZ_TARGET names (fuzz_parsers.h). A
// crash, a leak or undefined behaviour stops libFuzzer with the input kept; so does
// any exception but a refusal, since the library promises one clear InputError for
// bad input. SENSABLE_FUZZ_VERBOSE=1 prints each input's outcome (to check seeds).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

#include "tests/fuzz/fuzz_parsers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool verbose = std::getenv("SENSABLE_FUZZ_VERBOSE") != nullptr;
  std::string refusal;
  try {
    const auto outcome = sensable::fuzz::parseAs(SENSABLE_FUZZ_TARGET, {data, size}, &refusal);
    if (verbose) std::fprintf(stderr, "fuzz: %s\n", outcome == sensable::fuzz::Outcome::Parsed ? "parsed" : ("refused: " + refusal).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: %s let out a %s, not an InputError: %s\n", SENSABLE_FUZZ_TARGET, typeid(e).name(), e.what());
    std::abort();
  }
  return 0;
}
