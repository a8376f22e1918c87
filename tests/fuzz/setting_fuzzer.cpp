// Any text as a --set value: ParseSetting returns (solver, (option, value)) with non-empty
// parts and no control character, or throws PlanError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "benchmark_plan.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto [solver, setting] = ocp::bench::ParseSetting(text);
    if (solver.empty() || setting.first.empty() || setting.second.empty()) __builtin_trap();
    if (solver.find('.') != std::string::npos) __builtin_trap();
    for (const char c : text)
      if (static_cast<unsigned char>(c) < 0x20) __builtin_trap();
  } catch (const ocp::bench::PlanError&) {
  }
  return 0;
}
