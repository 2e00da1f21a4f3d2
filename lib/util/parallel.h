// The one parallel loop: items handed out one at a time to a few threads. Results must be written by item
// index (never accumulated across items in completion order), so no output depends on the thread count.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace nk {

// `requested` threads, or all cores for 0.
inline int thread_count(int requested) {
  return requested > 0 ? requested : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// Calls body(i) for every i in [0, n) on up to `threads` threads (0: all cores), the caller's included.
template <class Body>
void parallel_for(size_t n, int threads, const Body& body) {
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i; (i = next.fetch_add(1)) < n;) body(i);
  };
  const int t = static_cast<int>(std::min<size_t>(static_cast<size_t>(thread_count(threads)), std::max<size_t>(n, 1)));
  std::vector<std::thread> pool;
  for (int k = 1; k < t; ++k) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
}

}  // namespace nk
