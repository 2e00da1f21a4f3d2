// The one parallel loop: items handed out one at a time to a few threads. Results must be written by item
// index (never accumulated across items in completion order), so no output depends on the thread count.
#pragma once
#include <time.h>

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

// The calling thread's CPU time in nanoseconds (CLOCK_THREAD_CPUTIME_ID).
inline long long thread_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<long long>(t.tv_sec) * 1000000000LL + t.tv_nsec;
}

// Where the threads parallel_for starts add their CPU time when they end (stage_times.h's StageTimer sets it, so
// that a stage's time includes its workers'); workers inherit it, so nested loops report to the same place.
inline std::atomic<long long>*& worker_cpu_sink() {
  thread_local std::atomic<long long>* sink = nullptr;
  return sink;
}

// Calls body(i) for every i in [0, n) on up to `threads` threads (0: all cores), the caller's included.
template <class Body>
void parallel_for(size_t n, int threads, const Body& body) {
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i; (i = next.fetch_add(1)) < n;) body(i);
  };
  const int t = static_cast<int>(std::min<size_t>(static_cast<size_t>(thread_count(threads)), std::max<size_t>(n, 1)));
  std::atomic<long long>* sink = worker_cpu_sink();
  std::vector<std::thread> pool;
  for (int k = 1; k < t; ++k)
    pool.emplace_back([&worker, sink] {
      worker_cpu_sink() = sink;
      worker();
      if (sink) sink->fetch_add(thread_cpu_ns());
    });
  worker();
  for (auto& th : pool) th.join();
}

}  // namespace nk
