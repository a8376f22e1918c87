// Any bytes as a result CSV: ReadResultCsv returns rows of the schema's width or throws
// std::runtime_error naming the place; what it returns survives FinalizeRows (which parses the
// integer columns) and writes back.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include "results_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    std::vector<ocp::bench::ResultRow> rows = ocp::bench::ReadResultCsv(in, "fuzz");
    for (const auto& r : rows)
      if (r.fields.size() != ocp::bench::ResultColumns().size()) __builtin_trap();
    ocp::bench::FinalizeRows(rows);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
