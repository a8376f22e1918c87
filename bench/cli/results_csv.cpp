#include "results_csv.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <stdexcept>
#include <tuple>

#include "atomic_file.h"
#include "build_info.h"

namespace ocp::bench {
namespace {

std::string Number(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char text[32];
  std::snprintf(text, sizeof text, "%.12g", v);
  return text;
}

std::string Quote(const std::string& field) {
  if (field.find_first_of(",\"\n") == std::string::npos) return field;
  std::string quoted = "\"";
  for (char c : field) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string Run(const std::string& command) {
  std::string out;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    char buffer[256];
    while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
    pclose(pipe);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// The source tree's commit, "-dirty" if tracked files other than results/ and README.md differ
// from it (the main job rewrites results/ and the README's convergence table itself); "unknown"
// without git. Read once.
const std::string& GitRevision() {
  static const std::string revision = [] {
    const std::string git = "git -C \"" OCPBENCH_SOURCE_DIR "\" ";
    const std::string head = Run(git + "rev-parse --short HEAD 2>/dev/null");
    if (head.empty()) return std::string("unknown");
    const std::string changes = Run(git + "status --porcelain --untracked-files=no -- . ':(exclude)results' ':(exclude)README.md' 2>/dev/null");
    return head + (changes.empty() ? "" : "-dirty");
  }();
  return revision;
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

int ColumnIndex(const std::string& column) {
  const auto& columns = ResultColumns();
  const auto it = std::find(columns.begin(), columns.end(), column);
  if (it == columns.end()) throw std::logic_error("no result column '" + column + "'");
  return static_cast<int>(it - columns.begin());
}

double ToDouble(const std::string& s) {
  if (s.empty()) return NAN;
  return std::strtod(s.c_str(), nullptr);
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

const std::vector<std::string>& ResultColumns() {
  static const std::vector<std::string> columns = {
      "task",          "variant",        "form",         "solver",      "horizon",
      "integrator",    "theta_mode",     "nx",           "nu",          "np",
      "repeat",        "status",         "iterations",   "outer_iterations",
      "function_evaluations",            "cost",         "cost_gap",    "max_defect",
      "max_bound_violation",             "stationarity", "kkt_error",   "integration_error",
      "wall_ms",       "ms_per_iteration",
      "derivatives_ms", "backward_ms",   "forward_ms",   "theta",       "git_revision",
      "compiler_flags", "date",          "plan_hash",    "shard",       "shard_rows"};
  return columns;
}

const std::string& ResultRow::at(const std::string& column) const { return fields.at(ColumnIndex(column)); }
std::string& ResultRow::at(const std::string& column) { return fields.at(ColumnIndex(column)); }

ResultRow MakeResultRow(const RunContext& c, const SolveReport& r, double kkt_error, double integration_error) {
  ResultRow row;
  row.fields.assign(ResultColumns().size(), "");
  std::string theta;
  for (int i = 0; i < r.theta.size(); ++i) theta += (i ? " " : "") + Number(r.theta[i]);
  const double wall_ms = 1e3 * r.timing.total_s;
  row.at("task") = c.task;
  row.at("variant") = c.variant;
  row.at("form") = c.form;
  row.at("solver") = c.solver;
  row.at("horizon") = std::to_string(c.horizon);
  row.at("integrator") = c.integrator;
  row.at("theta_mode") = c.theta_mode;
  row.at("nx") = std::to_string(c.nx);
  row.at("nu") = std::to_string(c.nu);
  row.at("np") = std::to_string(c.np);
  row.at("repeat") = std::to_string(c.repeat);
  row.at("status") = SolveStatusName(r.status);
  row.at("iterations") = std::to_string(r.iterations);
  row.at("outer_iterations") = std::to_string(r.outer_iterations);
  row.at("function_evaluations") = std::to_string(r.function_evaluations);
  row.at("cost") = Number(r.cost);
  row.at("max_defect") = Number(r.max_defect);
  row.at("max_bound_violation") = Number(r.max_bound_violation);
  row.at("stationarity") = Number(r.stationarity);
  row.at("kkt_error") = std::isnan(kkt_error) ? "" : Number(kkt_error);
  row.at("integration_error") = std::isnan(integration_error) ? "" : Number(integration_error);
  row.at("wall_ms") = Number(wall_ms);
  row.at("ms_per_iteration") = r.iterations > 0 ? Number(wall_ms / r.iterations) : "";
  row.at("derivatives_ms") = Number(1e3 * r.timing.derivatives_s);
  row.at("backward_ms") = Number(1e3 * r.timing.backward_s);
  row.at("forward_ms") = Number(1e3 * r.timing.forward_s);
  row.at("theta") = theta;
  row.at("git_revision") = GitRevision();
  row.at("compiler_flags") = OCPBENCH_COMPILER " " OCPBENCH_BUILD_FLAGS;
  row.at("date") = UtcNow();
  row.at("plan_hash") = c.plan_hash;
  row.at("shard") = c.shard;
  row.at("shard_rows") = std::to_string(c.shard_rows);
  return row;
}

void FinalizeRows(std::vector<ResultRow>& rows) {
  using Group = std::tuple<std::string, std::string, std::string, std::string>;
  auto group = [](const ResultRow& r) { return Group{r.at("task"), r.at("horizon"), r.at("integrator"), r.at("theta_mode")}; };
  std::map<Group, double> best;
  for (const ResultRow& r : rows) {
    const double cost = ToDouble(r.at("cost"));
    if (r.at("status") != "converged" || !std::isfinite(cost)) continue;
    // An answer that lives on the discretisation's error is no one's target.
    if (ToDouble(r.at("integration_error")) > kIntegrationErrorArtefact) continue;
    auto [it, inserted] = best.emplace(group(r), cost);
    if (!inserted) it->second = std::min(it->second, cost);
  }
  for (ResultRow& r : rows) {
    const auto it = best.find(group(r));
    const double cost = ToDouble(r.at("cost"));
    r.at("cost_gap") = it == best.end() || !std::isfinite(cost)
                           ? ""
                           : Number((cost - it->second) / std::max(1.0, std::abs(it->second)));
  }
  std::stable_sort(rows.begin(), rows.end(), [](const ResultRow& a, const ResultRow& b) {
    auto key = [](const ResultRow& r) {
      return std::make_tuple(r.at("task"), std::stoi(r.at("horizon")), r.at("integrator"), r.at("solver"),
                             r.at("variant"), std::stoi(r.at("repeat")));
    };
    return key(a) < key(b);
  });
}

void WriteResultCsv(const std::string& path, const std::vector<ResultRow>& rows) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  const auto& columns = ResultColumns();
  for (size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
  out << "\n";
  for (const ResultRow& r : rows) {
    for (size_t i = 0; i < r.fields.size(); ++i) out << (i ? "," : "") << Quote(r.fields[i]);
    out << "\n";
  }
  file.Commit();
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

namespace {
bool IsInteger(const std::string& s) {
  if (s.empty()) return false;
  size_t i = s[0] == '-' ? 1 : 0;
  if (i == s.size()) return false;
  const size_t digits = s.size() - i;
  for (; i < s.size(); ++i)
    if (s[i] < '0' || s[i] > '9') return false;
  return digits <= 9;  // fits an int
}
bool IsNumber(const std::string& s) {
  if (s.empty() || s == "nan" || s == "-nan" || s == "inf" || s == "-inf") return true;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && s.find_first_of(" \t") == std::string::npos;
}
}  // namespace

std::vector<ResultRow> ReadResultCsv(const std::string& path, std::vector<int>* lines) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  return ReadResultCsv(in, path, lines);
}

std::vector<ResultRow> ReadResultCsv(std::istream& in, const std::string& path, std::vector<int>* lines) {
  static const std::vector<std::string> integers = {"horizon", "nx", "nu", "np", "repeat", "iterations",
                                                    "outer_iterations", "function_evaluations", "shard_rows"};
  static const std::vector<std::string> numbers = {"cost", "cost_gap", "max_defect", "max_bound_violation",
                                                   "stationarity", "kkt_error", "integration_error", "wall_ms", "ms_per_iteration", "derivatives_ms",
                                                   "backward_ms", "forward_ms"};
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ":1: the file is empty (a shard still running, or killed?)");
  const std::vector<std::string> header = SplitCsvLine(line);
  if (header != ResultColumns()) {
    std::vector<std::string> before_integration = ResultColumns();  // before the integration_error column
    before_integration.erase(std::find(before_integration.begin(), before_integration.end(), "integration_error"));
    if (header == before_integration)
      throw std::runtime_error(path + ":1: written by an older ocpbench (no integration_error column); run it again");
    std::vector<std::string> before_kkt = before_integration;  // and before the kkt_error column
    before_kkt.erase(std::find(before_kkt.begin(), before_kkt.end(), "kkt_error"));
    if (header == before_kkt)
      throw std::runtime_error(path + ":1: written by an older ocpbench (no kkt_error column); run it again");
    const std::vector<std::string> before_shards(before_kkt.begin(), before_kkt.end() - 3);
    if (header == before_shards)
      throw std::runtime_error(path + ":1: written by an older ocpbench (no plan_hash, shard, shard_rows columns); run it again");
    throw std::runtime_error(path + ":1: the header is not the ocpbench result schema");
  }
  std::vector<ResultRow> rows;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    ResultRow row{SplitCsvLine(line)};
    if (row.fields.size() != ResultColumns().size())
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " + std::to_string(row.fields.size()) +
                               " fields, the schema has " + std::to_string(ResultColumns().size()));
    auto check = [&](const std::vector<std::string>& columns, bool (*valid)(const std::string&), const char* what) {
      for (const std::string& column : columns) {
        const std::string& value = row.at(column);
        if (!valid(value))
          throw std::runtime_error(path + ":" + std::to_string(number) + ": column " +
                                   std::to_string(ColumnIndex(column) + 1) + " (" + column + "): '" +
                                   value.substr(0, 40) + "' is not " + what);
      }
    };
    check(integers, IsInteger, "an integer");
    check(numbers, IsNumber, "a number");
    rows.push_back(std::move(row));
    if (lines) lines->push_back(number);
  }
  return rows;
}

std::string SummaryBase(const std::string& path) {
  return path.size() > 4 && path.compare(path.size() - 4, 4, ".csv") == 0 ? path.substr(0, path.size() - 4) : path;
}

void WriteSummary(const std::vector<ResultRow>& rows, const std::string& csv_path, const std::string& markdown_path) {
  struct Cell {
    const ResultRow* first = nullptr;
    std::vector<double> wall, iterations;
  };
  using Key = std::tuple<std::string, int, std::string, std::string, std::string>;
  std::map<Key, Cell> cells;
  std::vector<Key> order;
  for (const ResultRow& r : rows) {
    const Key key{r.at("task"), std::stoi(r.at("horizon")), r.at("integrator"), r.at("solver"), r.at("variant")};
    auto [it, inserted] = cells.emplace(key, Cell{});
    if (inserted) {
      order.push_back(key);
      it->second.first = &r;
    }
    it->second.wall.push_back(ToDouble(r.at("wall_ms")));
    it->second.iterations.push_back(ToDouble(r.at("iterations")));
  }
  AtomicFile csv_file(csv_path), md_file(markdown_path);
  std::ostream& csv = csv_file.stream();
  std::ostream& md = md_file.stream();
  csv << "task,horizon,integrator,solver,variant,status,iterations_median,cost,cost_gap,kkt_error,integration_error,wall_ms_median,"
         "wall_ms_min,wall_ms_max,repeats\n";
  md << "| task | T | solver | status | iterations | cost | cost gap | KKT error | wall ms (median) | min–max |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Key& key : order) {
    const Cell& c = cells.at(key);
    const ResultRow& r = *c.first;
    const double wall = Median(c.wall), lo = *std::min_element(c.wall.begin(), c.wall.end()),
                 hi = *std::max_element(c.wall.begin(), c.wall.end());
    csv << Quote(r.at("task")) << "," << r.at("horizon") << "," << r.at("integrator") << "," << r.at("solver") << ","
        << Quote(r.at("variant")) << "," << r.at("status") << "," << Number(Median(c.iterations)) << "," << r.at("cost")
        << "," << r.at("cost_gap") << "," << r.at("kkt_error") << "," << r.at("integration_error") << "," << Number(wall) << "," << Number(lo) << "," << Number(hi) << ","
        << c.wall.size() << "\n";
    char line[512];
    const double gap = ToDouble(r.at("cost_gap"));
    char gap_text[32] = "–";
    if (std::isfinite(gap)) std::snprintf(gap_text, sizeof gap_text, "%.2g", gap);
    const double kkt = ToDouble(r.at("kkt_error"));
    char kkt_text[32] = "–";
    if (std::isfinite(kkt)) std::snprintf(kkt_text, sizeof kkt_text, "%.1e", kkt);
    std::snprintf(line, sizeof line, "| %s | %s | %s%s | %s | %.0f | %.8g | %s | %s | %.3g | %.3g–%.3g |\n",
                  r.at("task").c_str(), r.at("horizon").c_str(), r.at("solver").c_str(),
                  r.at("variant") == "default" ? "" : (" (" + r.at("variant") + ")").c_str(), r.at("status").c_str(),
                  Median(c.iterations), ToDouble(r.at("cost")), gap_text, kkt_text, wall,
                  lo, hi);
    md << line;
  }
  csv_file.Commit();
  md_file.Commit();
}

}  // namespace ocp::bench
