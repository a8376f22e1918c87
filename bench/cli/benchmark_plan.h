// A benchmark plan: which tasks, horizons and solvers to run, with which settings, how often,
// and where the tables go. Written as a small YAML subset (bench/plans/default.yaml):
//
//   name: default                # plan name (informational)
//   repeats: 3                   # timed runs per case, after one untimed warm-up
//   warmup: true
//   output: results/default.csv  # one row per run (schema: results_csv.h)
//   history: results/default_history.csv            # optional: per-iteration rows
//   trajectories: results/default_trajectories.csv  # optional: states/controls of each case
//   runs:
//     - task: cartpole
//       horizons: [50, 100]      # or horizon: 100; omitted: the task's default
//       solvers: [ddp, ipopt-fixed-theta]
//       integrator: rk4          # optional
//       init: continuation       # optional: initialisation strategy (initialization.h), default task
//       set: [ipopt-fixed-theta.tolerance=1e-10]   # optional: solver.option=value
//
// Only these keys, `key: value` lines, `- ` list items under `runs:` and flow lists `[a, b]`;
// '#' starts a comment. Anything else is a PlanError naming the line.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ocp::bench {

// The most stages a plan, `run` or `solve` accepts (beyond it the trajectories alone need
// gigabytes; the check names the horizon instead of failing with std::bad_alloc).
constexpr int kMaxHorizon = 1000000;

class PlanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PlanEntry {
  std::string task;
  std::vector<int> horizons;  // empty: the task's default (0)
  std::vector<std::string> solvers;
  std::string integrator = "rk4";
  std::string init = "task";  // initialisation strategy (initialization.h): task or continuation
  // (solver, option=value) pairs from "solver.option=value".
  std::vector<std::pair<std::string, std::pair<std::string, std::string>>> settings;
  int line = 0;  // where the run starts in its plan file (0: not from a file)
};

struct BenchmarkPlan {
  std::string source;  // the plan file (empty for `run`): errors found later name it and the line
  std::string name = "unnamed";
  int repeats = 3;
  bool warmup = true;
  std::string output;        // required to run
  std::string history;       // optional
  std::string trajectories;  // optional
  std::vector<PlanEntry> runs;
  // Not a plan key: `--resume` of run / plan. The rows already in `output` (same schema) are
  // kept, and only the repeats missing from it run (a killed sweep goes on where it stopped).
  bool resume = false;
};

// Parses "solver.option=value" (the solver's name has no '.'); throws PlanError.
std::pair<std::string, std::pair<std::string, std::string>> ParseSetting(const std::string& text);

// Parses plan text; `source` names it in errors ("bench/plans/default.yaml:12: ...").
BenchmarkPlan ParsePlan(const std::string& text, const std::string& source);
// Reads and parses a file; a missing file is a PlanError.
BenchmarkPlan LoadPlan(const std::string& path);

}  // namespace ocp::bench
