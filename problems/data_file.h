// The tasks' data files (data/*.csv): comment lines start with '#', the first other line names
// the columns, every further line is one row of comma-separated fields.
#pragma once

#include <string>
#include <vector>

namespace ocp::tasks {

struct DataRow {
  int line = 0;                     // 1-based line number in the file, for error messages
  std::vector<std::string> fields;  // as written (an empty field stays empty)
};

// Throws std::runtime_error("cannot read the <what> '<path>'") if the file cannot be opened.
std::vector<DataRow> ReadDataRows(const std::string& path, const std::string& what);

// Field `column` (0-based) of a row as a finite number (the whole field); else throws
// std::runtime_error("<path>:<line>: column <column + 1>: '<field>' is not a finite number").
double NumberField(const DataRow& row, int column, const std::string& path);

}  // namespace ocp::tasks
