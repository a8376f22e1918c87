// Joining tables: result shards into one table, with the checks that make a merged table
// trustworthy, and the per-iteration / trajectory shards that go with them.
//
// Every result row records its plan (plan_hash), its shard ("K/N") and the rows that shard
// holds when complete (results_csv.h). merge refuses, naming the file:
//   - an input that holds no rows (a shard still running, killed before its first case, or
//     cancelled while pending and left from an earlier run);
//   - a partial shard: fewer rows of its identity than shard_rows;
//   - a shard set with a member missing: plan P has shards K of N, but not all N — which is
//     also what a stale shard (from an edited plan, so another hash) looks like;
//   - the same shard twice, and the same case in two rows (unless duplicates may be replaced);
//   - with an expected plan hash (merge --plan), a shard of another plan.
// A complete shard set becomes one unsharded table: its rows say shard "0/1" and shard_rows =
// the set's rows, so the merge equals the unsharded run on every column but the times.
#pragma once

#include <string>
#include <vector>

#include "results_csv.h"

namespace ocp::bench {

struct MergeOptions {
  bool replace_duplicates = false;  // a case in two inputs: the later row wins (reported)
  std::string expected_plan_hash;   // non-empty: every row must be of this plan
};

// Reads, checks and joins result tables, writes `output` and its summaries; returns the rows.
// Throws PlanError naming the input (and line) on any of the faults above.
std::vector<ResultRow> MergeResultTables(const std::vector<std::string>& inputs, const std::string& output,
                                         const MergeOptions& options);

// Joins history or trajectory tables (the header tells which; all inputs must share it). Rows
// are grouped by case (task, horizon, integrator, solver, variant), each case kept whole and
// the cases ordered as the result rows are; a case in two inputs is an error naming both.
// Returns the number of data rows written.
size_t MergeDetailTables(const std::vector<std::string>& inputs, const std::string& output);

}  // namespace ocp::bench
