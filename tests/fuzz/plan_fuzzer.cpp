// Any text as a plan file: ParsePlan returns a plan or throws PlanError, never anything else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "benchmark_plan.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ocp::bench::BenchmarkPlan plan = ocp::bench::ParsePlan(text, "fuzz");
    if (plan.runs.empty()) __builtin_trap();  // a parsed plan has runs
  } catch (const ocp::bench::PlanError&) {
  }
  return 0;
}
