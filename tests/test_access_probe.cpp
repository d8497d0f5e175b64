// The memory-access probe behind `sensable bench access`: its three passes must make
// the stores and sums they claim, or the costs it reports compare unlike work.
#include <cstddef>
#include <vector>

#include "bench/access_bench.h"
#include "engine/core/error.h"
#include "tests/support/gpu_test.h"

using namespace sensable;
using bench::AccessForm;

GPU_TEST_CASE("the access probe's three forms make the same sums, from loads or from indices", "[bench][access]") {
  // 1001 outputs: an odd count, so the last invocation makes one output of its two,
  // and not a multiple of the 64-wide workgroup.
  const std::size_t count = 1001;
  const int taps = bench::AccessProbe::kTaps;
  std::vector<float> source(4 * (count + taps - 1));
  for (std::size_t i = 0; i < source.size(); ++i) source[i] = static_cast<float>((i * 37) % 101);
  bench::AccessProbe probe(test::context(), count, source);
  for (const AccessForm form : bench::kAccessForms) {
    INFO(bench::accessFormName(form));
    probe.run(form);
    const std::vector<float> out = probe.result(form);
    REQUIRE(out.size() == 4 * count);
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < count; ++i)
      for (std::size_t c = 0; c < 4; ++c) {
        float expected = 0;  // whole numbers below 2^24: the float sums are exact
        for (int k = 0; k < taps; ++k)
          expected += form == AccessForm::NoLoads ? static_cast<float>(i + std::size_t(k)) : source[4 * (i + std::size_t(k)) + c];
        wrong += out[4 * i + c] != expected;
      }
    CHECK(wrong == 0);
  }
}

GPU_TEST_CASE("the access probe refuses a source of the wrong size and an empty count", "[bench][access]") {
  std::vector<float> short_source(4 * 10);
  CHECK_THROWS_AS(bench::AccessProbe(test::context(), 10, short_source), InputError);
  CHECK_THROWS_AS(bench::AccessProbe(test::context(), 0, std::vector<float>(4 * 4)), InputError);
}
