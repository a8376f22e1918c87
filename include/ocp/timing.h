// Wall-clock helpers shared by the solvers' timing splits.
#pragma once

#include <chrono>

namespace ocp {

using Clock = std::chrono::steady_clock;
// Seconds elapsed since `since`.
inline double SecondsSince(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

}  // namespace ocp
