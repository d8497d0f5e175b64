#pragma once
// Independent work items split over the host's cores. The split does not change any
// result: item i is computed the same way whichever thread takes it.
#include <algorithm>
#include <cstddef>
#include <future>
#include <thread>
#include <vector>

namespace sensable {

// Calls body(i) for every i in [0, count), on up to one thread per core (the calling
// thread waits). Rethrows an item's exception once all threads have finished.
template <class Body>
void parallelFor(std::size_t count, const Body& body) {
  if (count == 0) return;
  const std::size_t threads = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, count);
  std::vector<std::future<void>> parts;
  for (std::size_t t = 0; t < threads; ++t)
    parts.push_back(std::async(std::launch::async, [&body, t, threads, count] {
      for (std::size_t i = t; i < count; i += threads) body(i);
    }));
  for (std::future<void>& part : parts) part.wait();
  for (std::future<void>& part : parts) part.get();
}

}  // namespace sensable
