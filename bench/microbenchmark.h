// Timing for the micro-benchmark programs (bench/*_benchmark.cpp): the median over 7 batches of
// calls, each batch long enough to swamp the clock. Times are for comparisons within one run.
#pragma once

#include <algorithm>
#include <chrono>
#include <functional>
#include <vector>

namespace ocp::bench {

// Median µs per call of `f` over 7 batches of at least `min_batch_s` seconds each.
inline double MicrosecondsPerCall(const std::function<void()>& f, double min_batch_s = 2e-3) {
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  long calls = 1;
  for (;;) {
    const auto start = Clock::now();
    for (long i = 0; i < calls; ++i) f();
    if (seconds(start, Clock::now()) >= min_batch_s || calls > (1L << 28)) break;
    calls *= 2;
  }
  std::vector<double> batches;
  for (int b = 0; b < 7; ++b) {
    const auto start = Clock::now();
    for (long i = 0; i < calls; ++i) f();
    batches.push_back(1e6 * seconds(start, Clock::now()) / static_cast<double>(calls));
  }
  std::nth_element(batches.begin(), batches.begin() + 3, batches.end());
  return batches[3];
}

// Keeps the optimiser from dropping a result it thinks unused.
inline void Use(const void* p) { asm volatile("" : : "r"(p) : "memory"); }

}  // namespace ocp::bench
