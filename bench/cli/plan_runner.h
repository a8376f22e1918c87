// Runs a benchmark plan (or one shard of it) and writes its tables: the plan is expanded into
// cases (run entry × horizon × solver, in plan order), each case is one untimed warm-up solve
// (if the plan asks) and `repeats` timed solves, one result row each. Shard K of N takes the
// cases whose index i has i mod N == K, so N shards cover the plan exactly once and each
// case's repeats stay together.
#pragma once

#include <string>
#include <vector>

#include "benchmark_plan.h"
#include "initialization.h"
#include "results_csv.h"
#include "solver_registry.h"

namespace ocp::bench {

struct Shard {
  int index = 0, count = 1;  // K and N
};
// "K/N" with 0 <= K < N; throws PlanError otherwise.
Shard ParseShard(const std::string& text);

struct Case {
  std::string task, solver, integrator, variant;
  int horizon = 0;  // 0: the task's default
  SolverSettings settings;
  Initialization init = Initialization::kTask;
  // Whether the history and trajectory tables record this case: only a task's smallest horizon
  // in the plan (what the convergence and trajectory plots show), to keep the tables small.
  bool record_details = true;
};

// All cases of the plan, validated (tasks, solvers, settings, integrators exist and settings
// name solvers of their run); throws PlanError naming the first problem.
std::vector<Case> ExpandPlan(const BenchmarkPlan& plan);
// The cases of one shard.
std::vector<Case> SelectShard(const std::vector<Case>& cases, const Shard& shard);

// A fingerprint of the whole plan — every case's task, horizon, integrator, solver, variant
// (settings and initialisation) in plan order, the repeats and the warm-up — as 16 hex digits
// (FNV-1a, 64 bits). Every shard of a plan records the same one; a shard left from an edited
// plan records another.
std::string PlanHash(const std::vector<Case>& all_cases, int repeats, bool warmup);

// What a run's rows say of the run (results_csv.h: plan_hash, shard, shard_rows).
struct ShardIdentity {
  std::string plan_hash;
  Shard shard;
  int rows = 0;  // the rows of the complete shard: its cases × repeats
};
// The identity of shard `shard` of a plan whose cases are `all_cases`.
ShardIdentity IdentityOf(const std::vector<Case>& all_cases, const BenchmarkPlan& plan, const Shard& shard);

constexpr int kMaxHistoryRows = 1000;

struct RunOutput {
  std::vector<ResultRow> rows;
  int unusable = 0;             // rows whose status is not converged / max_iterations
  int cases_run = 0;            // cases whose every repeat finished
  int cases_total = 0;
  int interrupting_signal = 0;  // SIGINT / SIGTERM that ended the run early; 0 if it ran to the end
};

// Runs the cases, writes plan.output (and history / trajectories if set), returns the rows.
// The history keeps at most kMaxHistoryRows records per run (every k-th, and always the last).
// Progress on stderr unless quiet: case, repeat, status, elapsed and ETA.
// Outputs: all checked before the first solve (CheckOutputPaths), each written as an AtomicFile.
// On SIGINT or SIGTERM the solve under way finishes and the run stops there: the tables hold
// every finished row and interrupting_signal says why (a second signal ends the process at once).
// `identity` is written into every row; --resume keeps only rows of the same identity and
// refuses an output written by another plan or shard. Without one, the cases are taken as the
// whole plan (unsharded).
RunOutput RunPlan(const BenchmarkPlan& plan, const std::vector<Case>& cases, bool quiet,
                  const ShardIdentity* identity = nullptr);

}  // namespace ocp::bench
