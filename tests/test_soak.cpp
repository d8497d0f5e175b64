// bench soak's verdict (bench/soak_bench.h): growth is a trend of the settled
// samples, not a single page the allocator trims and takes back.
#include <catch2/catch.hpp>

#include "bench/soak_bench.h"

using sensable::bench::SoakPhase;
using sensable::bench::SoakSample;

namespace {

SoakPhase phaseOf(const std::vector<double>& rss, double gpu_step = 0) {
  SoakPhase p;
  p.name = "test";
  for (std::size_t i = 0; i < rss.size(); ++i) {
    SoakSample s;
    s.count = long(i + 1) * 1000;
    s.rss_mib = rss[i];
    s.gpu_reserved_mib = 128 + gpu_step * double(i);
    p.settled.push_back(s);
  }
  p.samples = p.settled;
  return p;
}

}  // namespace

TEST_CASE("a soak passes flat memory with 1 MiB steps either way, and fails a leak", "[soak]") {
  // The tracker's RSS on the CI machine: 231.4, 232.4 or 233.4 MiB, in no order.
  std::vector<double> steps;
  for (int i = 0; i < 100; ++i) steps.push_back(231.43 + double((i * 7) % 3 == 0) + double(i % 17 == 5));
  const SoakPhase flat = phaseOf(steps);
  CHECK(flat.rss_growth_mib() < 1.0);
  CHECK(flat.passed());

  std::vector<double> leak;
  for (int i = 0; i < 100; ++i) leak.push_back(231.43 + 0.02 * i);  // 2 MiB over the run
  const SoakPhase leaking = phaseOf(leak);
  CHECK(leaking.rss_growth_mib() == Approx(1.6 + 0.02 * 8).margin(0.2));
  CHECK_FALSE(leaking.passed());

  const SoakPhase gpu = phaseOf(std::vector<double>(100, 231.43), 0.25);  // a quarter MiB of GPU memory a sample
  CHECK(gpu.gpu_growth_mib() > 0);
  CHECK_FALSE(gpu.passed());
  CHECK_FALSE(phaseOf({231.43}).passed());  // nothing after the warm-up to judge
}
