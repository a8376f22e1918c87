// The benchmark tables. One row per task × solver × horizon × repeat, in this fixed schema
// (header line first; the order of columns is part of the schema):
//
//   task, variant (the solver settings, "default" if none), form, solver, horizon, integrator,
//   theta_mode (free / fixed / none: whether the solver optimises θ; free-no-process-noise for
//   ceres-single-shooting, which solves a window without process noise; cost_gap compares within it),
//   nx, nu, np, repeat (0-based, after the warm-up), status, iterations, outer_iterations,
//   function_evaluations, cost, cost_gap ((cost − best) / max(1, |best|), best = lowest cost of a
//   converged row with the same task, horizon, integrator and theta_mode whose integration_error
//   is at most kIntegrationErrorArtefact; empty if none),
//   max_defect, max_bound_violation, stationarity (the solver's own measure), kkt_error (the same
//   check for every solver: the transcription's KKT error at the returned trajectory,
//   ocp/kkt_residual.h; empty where it does not apply or could not be computed), integration_error
//   (the returned trajectory's local integration error against 16× finer steps, ocp/integration_error.h;
//   empty for models that are not discretised continuous ones), wall_ms, ms_per_iteration,
//   derivatives_ms, backward_ms (backward pass / KKT factorisation), forward_ms (forward pass /
//   line search), theta (space-separated), git_revision, compiler_flags, date (UTC, ISO 8601),
//   plan_hash (16 hex digits: the whole plan's cases and repeats, PlanHash in plan_runner.h),
//   shard ("K/N"; "0/1" unsharded) and shard_rows (the rows that shard holds when complete):
//   what lets merge and --resume refuse a missing, partial or stale shard.
//
// Rows are written sorted by (task, horizon, integrator, solver, variant, repeat), so that the
// merge of shards equals the unsharded run row for row.
#pragma once

#include <istream>
#include <limits>
#include <string>
#include <vector>

#include "ocp/solve_report.h"

namespace ocp::bench {

// The column names, in order.
const std::vector<std::string>& ResultColumns();

struct ResultRow {
  std::vector<std::string> fields;  // one per column, as text
  const std::string& at(const std::string& column) const;
  std::string& at(const std::string& column);
};

// What a row records besides the report.
struct RunContext {
  std::string task, variant, form, solver, integrator, theta_mode;
  int horizon = 0, nx = 0, nu = 0, np = 0, repeat = 0;
  std::string plan_hash, shard = "0/1";
  int shard_rows = 0;
};
// Above this integration_error an answer is taken for a discretisation artefact: it does not set
// its group's best cost (FinalizeRows), and the convergence table says so. Measured over the
// solver sweep and the same at 0.7 T and 1.5 T (1537 converged rows): physical answers read at
// most 1.2e-2 (lift_cruise_landing at T = 84, a coarse grid; the main job's hang glider at T = 50,
// two RK4 steps per stage, 2.9e-2), artefacts 0.23 and more (the pendulum, cart-pole and acrobot
// with θ free at their parameter bounds, 0.23–30; the hang glider's 5396 m at T = 150, 1.3).
constexpr double kIntegrationErrorArtefact = 0.1;

// kkt_error, integration_error: NaN writes an empty field.
ResultRow MakeResultRow(const RunContext& context, const SolveReport& report,
                        double kkt_error = std::numeric_limits<double>::quiet_NaN(),
                        double integration_error = std::numeric_limits<double>::quiet_NaN());

// Fills cost_gap of every row (see the schema) and sorts the rows.
void FinalizeRows(std::vector<ResultRow>& rows);

// CSV text with a header; fields quoted when they hold a comma, quote or newline. Written as an
// AtomicFile (atomic_file.h): complete or not at all.
void WriteResultCsv(const std::string& path, const std::vector<ResultRow>& rows);
// Reads a file written by WriteResultCsv; throws std::runtime_error if the header differs from
// the schema or a row has the wrong number of fields (naming the file and line).
// Numbers are read strictly: integer columns hold integers, number columns a number, nan, inf
// or nothing; a bad field is named by file, line and column. `lines` receives each row's line.
std::vector<ResultRow> ReadResultCsv(const std::string& path, std::vector<int>* lines = nullptr);
// The same from a stream; `source` names it in errors.
std::vector<ResultRow> ReadResultCsv(std::istream& in, const std::string& source, std::vector<int>* lines = nullptr);

// Where a table's summaries go: the path without ".csv"; "<base>_summary.csv" and ".md".
std::string SummaryBase(const std::string& table_path);

// Per (task, horizon, integrator, solver, variant): median / min / max wall time, median
// iterations, status and cost of the first repeat; as CSV and as a Markdown table (AtomicFiles).
void WriteSummary(const std::vector<ResultRow>& rows, const std::string& csv_path, const std::string& markdown_path);

// Splits one CSV line (RFC 4180 quoting); exposed for the tests.
std::vector<std::string> SplitCsvLine(const std::string& line);

}  // namespace ocp::bench
