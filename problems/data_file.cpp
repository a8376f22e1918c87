#include "problems/data_file.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ocp::tasks {

std::vector<DataRow> ReadDataRows(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the " + what + " '" + path + "'");
  std::vector<DataRow> rows;
  bool header = true;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    if (header) {  // the column names
      header = false;
      continue;
    }
    DataRow row{number, {}};
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) row.fields.push_back(field);
    if (!line.empty() && line.back() == ',') row.fields.emplace_back();  // a trailing empty field
    rows.push_back(std::move(row));
  }
  return rows;
}

double NumberField(const DataRow& row, int column, const std::string& path) {
  const std::string& field = row.fields.at(static_cast<size_t>(column));
  char* end = nullptr;
  const double value = std::strtod(field.c_str(), &end);
  if (field.empty() || *end != '\0' || !std::isfinite(value))
    throw std::runtime_error(path + ":" + std::to_string(row.line) + ": column " + std::to_string(column + 1) + ": '" +
                             field + "' is not a finite number");
  return value;
}

}  // namespace ocp::tasks
