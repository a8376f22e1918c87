#include "benchmark_plan.h"

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace ocp::bench {
namespace {

// A message quotes at most this much of what it names (a 2 MB line was echoed whole).
constexpr size_t kMaxMessage = 240;
std::string Cut(const std::string& message) {
  return message.size() <= kMaxMessage ? message : message.substr(0, kMaxMessage) + "... (cut)";
}

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

class Parser {
 public:
  Parser(const std::string& source) : source_(source) {}
  [[noreturn]] void Fail(const std::string& what) const {
    throw PlanError(source_ + ":" + std::to_string(line_) + ": " + Cut(what));
  }
  void SetLine(int line) { line_ = line; }

  int Int(const std::string& key, const std::string& text) const {
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno == ERANGE || v < 0 || v > 1000000000L)
      Fail(key + ": '" + text + "' is not a non-negative integer");
    return static_cast<int>(v);
  }
  bool Bool(const std::string& key, const std::string& text) const {
    if (text == "true") return true;
    if (text == "false") return false;
    Fail(key + ": '" + text + "' is not true or false");
  }
  // "[a, b, c]" or a single scalar "a".
  std::vector<std::string> List(const std::string& key, const std::string& text) const {
    std::vector<std::string> items;
    if (text.empty()) Fail(key + ": empty value");
    if (text.front() != '[') return {text};
    if (text.back() != ']') Fail(key + ": a list must end with ']'");
    std::stringstream inner(text.substr(1, text.size() - 2));
    std::string item;
    while (std::getline(inner, item, ',')) {
      item = Trim(item);
      if (item.empty()) Fail(key + ": empty list item");
      items.push_back(item);
    }
    if (items.empty()) Fail(key + ": empty list");
    return items;
  }

 private:
  std::string source_;
  int line_ = 0;
};

}  // namespace

std::pair<std::string, std::pair<std::string, std::string>> ParseSetting(const std::string& text) {
  const size_t dot = text.find('.'), eq = text.find('=');
  if (dot == std::string::npos || eq == std::string::npos || dot == 0 || eq < dot + 2 || eq + 1 >= text.size())
    throw PlanError(Cut("setting '" + text + "' is not solver.option=value"));
  // The value goes into the variant column: a control character (a newline) would not read back.
  for (const char c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      throw PlanError(Cut("setting '" + text + "' holds a control character"));
  return {text.substr(0, dot), {text.substr(dot + 1, eq - dot - 1), text.substr(eq + 1)}};
}

BenchmarkPlan ParsePlan(const std::string& text, const std::string& source) {
  Parser parser(source);
  BenchmarkPlan plan;
  plan.source = source;
  std::stringstream lines(text);
  std::string raw;
  bool in_runs = false;
  int number = 0;
  while (std::getline(lines, raw)) {
    parser.SetLine(++number);
    const size_t hash = raw.find('#');
    std::string line = hash == std::string::npos ? raw : raw.substr(0, hash);
    if (Trim(line).empty()) continue;
    if (line.find('\t') != std::string::npos) parser.Fail("tabs are not allowed; indent with spaces");
    const size_t indent = line.find_first_not_of(' ');
    line = Trim(line);
    bool new_item = false;
    if (line.rfind("- ", 0) == 0) {
      if (!in_runs || indent == 0) parser.Fail("a list item '- ' is only allowed under 'runs:'");
      new_item = true;
      line = Trim(line.substr(2));
      plan.runs.emplace_back();
      plan.runs.back().line = number;
    }
    const size_t colon = line.find(':');
    if (colon == std::string::npos) parser.Fail("expected 'key: value', got '" + line + "'");
    const std::string key = Trim(line.substr(0, colon)), value = Trim(line.substr(colon + 1));
    if (indent == 0 && !new_item) {
      in_runs = false;
      if (key == "runs") {
        if (!value.empty()) parser.Fail("'runs:' takes an indented list of '- task: ...' items");
        in_runs = true;
      } else if (key == "name") {
        plan.name = value;
      } else if (key == "repeats") {
        plan.repeats = parser.Int(key, value);
        if (plan.repeats < 1) parser.Fail("repeats must be >= 1");
      } else if (key == "warmup") {
        plan.warmup = parser.Bool(key, value);
      } else if (key == "output") {
        plan.output = value;
      } else if (key == "history") {
        plan.history = value;
      } else if (key == "trajectories") {
        plan.trajectories = value;
      } else {
        parser.Fail("unknown key '" + key + "' (known: name, repeats, warmup, output, history, trajectories, runs)");
      }
      continue;
    }
    if (!in_runs || plan.runs.empty()) parser.Fail("indented '" + key + "' outside a runs item");
    PlanEntry& entry = plan.runs.back();
    if (key == "task") {
      entry.task = value;
    } else if (key == "horizon" || key == "horizons") {
      for (const std::string& h : parser.List(key, value)) {
        entry.horizons.push_back(parser.Int(key, h));
        if (entry.horizons.back() > kMaxHorizon)
          parser.Fail(key + ": " + h + " stages is more than " + std::to_string(kMaxHorizon));
      }
    } else if (key == "solvers" || key == "solver") {
      entry.solvers = parser.List(key, value);
    } else if (key == "integrator") {
      entry.integrator = value;
    } else if (key == "init") {
      entry.init = value;
    } else if (key == "set") {
      for (const std::string& s : parser.List(key, value)) {
        try {
          entry.settings.push_back(ParseSetting(s));
        } catch (const PlanError& e) {
          parser.Fail(e.what());
        }
      }
    } else {
      parser.Fail("unknown run key '" + key + "' (known: task, horizon(s), solver(s), integrator, init, set)");
    }
  }
  parser.SetLine(number);
  if (plan.runs.empty()) parser.Fail("the plan has no runs");
  for (size_t i = 0; i < plan.runs.size(); ++i) {
    if (plan.runs[i].task.empty()) throw PlanError(source + ": run " + std::to_string(i + 1) + " has no task");
    if (plan.runs[i].solvers.empty()) throw PlanError(source + ": run " + std::to_string(i + 1) + " has no solvers");
  }
  return plan;
}

BenchmarkPlan LoadPlan(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) throw PlanError("plan file '" + path + "' is a directory");
  std::ifstream in(path);
  if (!in) throw PlanError("cannot read plan file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return ParsePlan(text.str(), path);
}

}  // namespace ocp::bench
