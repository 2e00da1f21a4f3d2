// CPU time per stage of a compile (issue #21): each worker times its own stages on its own thread's clock, the
// totals are sums over materials, so they say what a stage costs whatever the thread count.
#pragma once
#include <time.h>

#include <string>
#include <utility>
#include <vector>

#include "parallel.h"

namespace nk {

// The calling thread's CPU time in seconds (CLOCK_THREAD_CPUTIME_ID).
inline double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The whole process's CPU time in seconds (CLOCK_PROCESS_CPUTIME_ID): for a stage that runs alone on many threads.
inline double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Named CPU-second totals, in the order each name was first added.
struct StageTimes {
  std::vector<std::pair<std::string, double>> stages;
  void add(const std::string& name, double seconds) {
    for (auto& s : stages)
      if (s.first == name) {
        s.second += seconds;
        return;
      }
    stages.emplace_back(name, seconds);
  }
  void add(const StageTimes& other) {
    for (const auto& s : other.stages) add(s.first, s.second);
  }
  double total() const {
    double t = 0;
    for (const auto& s : stages) t += s.second;
    return t;
  }
};

// Adds the CPU time from construction to stop() (or destruction) to `times` under `name`: the calling thread's
// and that of every worker parallel_for starts meanwhile from it (parallel.h's worker_cpu_sink).
class StageTimer {
 public:
  StageTimer(StageTimes& times, std::string name)
      : times_(times), name_(std::move(name)), outer_(worker_cpu_sink()), t0_(thread_cpu_ns()) {
    worker_cpu_sink() = &workers_;
  }
  ~StageTimer() { stop(); }
  void stop() {
    if (stopped_) return;
    stopped_ = true;
    worker_cpu_sink() = outer_;
    times_.add(name_, 1e-9 * static_cast<double>(thread_cpu_ns() - t0_ + workers_.load()));
  }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  StageTimes& times_;
  std::string name_;
  std::atomic<long long> workers_{0};
  std::atomic<long long>* outer_;
  long long t0_;
  bool stopped_ = false;
};

}  // namespace nk
