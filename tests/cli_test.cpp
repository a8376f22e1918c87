// The CLI's pieces: plan parsing (and its errors with line numbers), settings and shards, plan
// validation, a tiny plan end to end (CSV header = schema, rows parse), and the merge of shards
// equal to the unsharded run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <atomic>
#include <filesystem>
#include <set>
#include <thread>

#include "cli/atomic_file.h"
#include "cli/benchmark_plan.h"
#include "cli/initialization.h"
#include "cli/plan_runner.h"
#include "cli/results_csv.h"
#include "cli/shard_merge.h"
#include "ocp/warm_start.h"
#include "problems/registry.h"

namespace ocp::bench {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(Cli, ParsesAPlan) {
  const BenchmarkPlan plan = ParsePlan(R"(# a comment
name: tiny
repeats: 2
warmup: false
output: out.csv   # trailing comment
runs:
  - task: lqr
    horizons: [10, 20]
    solvers: [ddp, ipopt]
    set: [ipopt.tolerance=1e-10, ddp.max_iterations=50]
  - task: pendulum
    solver: ilqr
)",
                                       "test.yaml");
  EXPECT_EQ(plan.name, "tiny");
  EXPECT_EQ(plan.repeats, 2);
  EXPECT_FALSE(plan.warmup);
  EXPECT_EQ(plan.output, "out.csv");
  ASSERT_EQ(plan.runs.size(), 2u);
  EXPECT_EQ(plan.runs[0].horizons, (std::vector<int>{10, 20}));
  EXPECT_EQ(plan.runs[0].solvers, (std::vector<std::string>{"ddp", "ipopt"}));
  ASSERT_EQ(plan.runs[0].settings.size(), 2u);
  EXPECT_EQ(plan.runs[0].settings[0].first, "ipopt");
  EXPECT_EQ(plan.runs[0].settings[0].second.first, "tolerance");
  EXPECT_EQ(plan.runs[0].settings[0].second.second, "1e-10");
  EXPECT_EQ(plan.runs[1].solvers, (std::vector<std::string>{"ilqr"}));
  EXPECT_TRUE(plan.runs[1].horizons.empty());
}

TEST(Cli, MalformedPlansNameTheLine) {
  EXPECT_NE(ErrorOf([] { ParsePlan("output: x.csv\nrepeat: 3\nruns:\n  - task: lqr\n    solvers: [ddp]\n", "p"); })
                .find("p:2: unknown key 'repeat'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParsePlan("runs:\n  - task: lqr\n    horizons: [10, x]\n    solvers: [ddp]\n", "p"); })
                .find("p:3: horizons: 'x' is not a non-negative integer"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParsePlan("runs:\n  - task: lqr\n    solvers: [ddp\n", "p"); }).find("p:3:"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParsePlan("name: x\n", "p"); }).find("no runs"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParsePlan("runs:\n  - task: lqr\n", "p"); }).find("no solvers"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParsePlan("runs:\n  - task: lqr\n    solvers: [ddp]\n    set: [ddp]\n", "p"); })
                .find("not solver.option=value"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { LoadPlan("/nonexistent/plan.yaml"); }).find("cannot read"), std::string::npos);
  EXPECT_NE(ErrorOf([] { LoadPlan("/tmp"); }).find("is a directory"), std::string::npos);
  // A huge bad line is quoted in part (it was echoed whole), a horizon beyond kMaxHorizon named.
  const std::string huge = "runs:\n  - task: lqr\n    " + std::string(2000000, 'k') + ": 1\n";
  const std::string message = ErrorOf([&] { ParsePlan(huge, "p"); });
  EXPECT_NE(message.find("p:3:"), std::string::npos);
  EXPECT_LT(message.size(), 400u);
  EXPECT_NE(ErrorOf([] { ParsePlan("runs:\n  - task: lqr\n    horizon: 2000000\n    solvers: [ddp]\n", "p"); })
                .find("more than 1000000"),
            std::string::npos);
  // A value must read back from the variant column: no control characters.
  EXPECT_NE(ErrorOf([] { ParseSetting("ddp.verbose=tr\nue"); }).find("control character"), std::string::npos);
}

TEST(Cli, ShardsAndSettings) {
  EXPECT_EQ(ParseShard("2/5").index, 2);
  EXPECT_EQ(ParseShard("2/5").count, 5);
  EXPECT_NE(ErrorOf([] { ParseShard("5/5"); }).find("out of range"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseShard("-1/5"); }).find("out of range"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseShard("2of5"); }).find("is not K/N"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseShard("1/2x"); }).find("is not K/N"), std::string::npos);
  const auto s = ParseSetting("ddp-al.inner.max_iterations=7");
  EXPECT_EQ(s.first, "ddp-al");
  EXPECT_EQ(s.second.first, "inner.max_iterations");
  EXPECT_EQ(s.second.second, "7");
}

BenchmarkPlan PlanWith(const std::string& runs) {
  return ParsePlan("output: x.csv\nruns:\n" + runs, "p");
}

TEST(Cli, ExpansionValidatesTasksSolversAndOptions) {
  EXPECT_NE(ErrorOf([] { ExpandPlan(PlanWith("  - task: segway\n    solvers: [ddp]\n")); }).find("unknown task 'segway'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ExpandPlan(PlanWith("  - task: lqr\n    solvers: [newton]\n")); }).find("unknown solver 'newton'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ExpandPlan(PlanWith("  - task: lqr\n    solvers: [ddp]\n    set: [ddp.tolx=1]\n")); })
                .find("unknown option 'tolx' for solver ddp"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ExpandPlan(PlanWith("  - task: lqr\n    solvers: [ddp]\n    set: [ddp.max_iterations=many]\n")); })
                .find("'many' is not an integer"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ExpandPlan(PlanWith("  - task: lqr\n    solvers: [ddp]\n    set: [ipopt.tolerance=1]\n")); })
                .find("which this run does not use"),
            std::string::npos);
  // Values are held to each option's rule at expansion, before any solve (a negative limit or
  // an infinite tolerance ran the whole plan into invalid_options rows, or "converged").
  EXPECT_NE(ErrorOf([] { ExpandPlan(PlanWith("  - task: lqr\n    solvers: [ddp]\n    set: [ddp.max_iterations=-5]\n")); })
                .find("max_iterations"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ExpandPlan(PlanWith("  - task: lqr\n    solvers: [sqp]\n    set: [sqp.tolerance=inf]\n")); })
                .find("tolerance must be finite"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ExpandPlan(PlanWith("  - task: lqr\n    solvers: [ipopt]\n    set: [ipopt.linear_solver=bogus]\n")); })
                .find("linear_solver 'bogus'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ExpandPlan(PlanWith("  - task: lqr\n    solvers: [ddp]\n    integrator: rk5\n")); })
                .find("rk5"),
            std::string::npos);
  const auto cases = ExpandPlan(PlanWith("  - task: lqr\n    horizons: [10, 20, 30]\n    solvers: [ddp, ilqr, sqp]\n"));
  ASSERT_EQ(cases.size(), 9u);
  // Shards partition the cases.
  std::multiset<std::string> seen;
  for (int k = 0; k < 4; ++k)
    for (const Case& c : SelectShard(cases, {k, 4})) seen.insert(c.solver + std::to_string(c.horizon));
  EXPECT_EQ(seen.size(), 9u);
  EXPECT_EQ(std::set<std::string>(seen.begin(), seen.end()).size(), 9u);
}

TEST(Cli, InitialisationStrategies) {
  EXPECT_NE(ErrorOf([] { ExpandPlan(PlanWith("  - task: lqr\n    solvers: [ddp]\n    init: random\n")); })
                .find("unknown initialisation 'random' (known: task, continuation)"),
            std::string::npos);
  const auto cases = ExpandPlan(PlanWith("  - task: lqr\n    solvers: [ddp, sqp]\n    init: continuation\n"
                                         "    set: [sqp.tolerance=1e-9]\n"));
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0].init, Initialization::kContinuation);
  EXPECT_EQ(cases[0].variant, "init=continuation");
  EXPECT_EQ(cases[1].variant, "tolerance=1e-9;init=continuation");

  // Grids halve down to the minimum, coarsest first; too short a horizon is one grid.
  EXPECT_EQ(ContinuationHorizons(800), (std::vector<int>{50, 100, 200, 400, 800}));
  EXPECT_EQ(ContinuationHorizons(99), (std::vector<int>{99}));
  EXPECT_EQ(ContinuationHorizons(100), (std::vector<int>{50, 100}));

  // Resampling: controls piecewise constant in time, states linear, θ carried.
  const tasks::TaskInfo& task = tasks::FindTask("pendulum");
  const Problem coarse = task.make({2, Integrator::kRK4}), fine = task.make({4, Integrator::kRK4});
  SolveReport r;
  r.controls = (Matrix(1, 2) << 0.5, -0.25).finished();
  r.states = (Matrix(2, 3) << 0, 1, 2, 10, 20, 30).finished();
  r.theta = coarse.nominal_theta() * 1.1;
  const Problem seeded = ResampledStart(fine, r);
  EXPECT_EQ(seeded.initial_controls(), (Matrix(1, 4) << 0.5, 0.5, -0.25, -0.25).finished());
  EXPECT_EQ(seeded.initial_states(), (Matrix(2, 5) << 0, 0.5, 1, 1.5, 2, 10, 15, 20, 25, 30).finished());
  EXPECT_EQ(seeded.nominal_theta(), r.theta);

  // End to end: the report sums the grids' iterations and says which grids ran.
  const Problem p = task.make({100, Integrator::kRK4});
  const SolveReport plain = SolveWithInitialization("pendulum", {100, Integrator::kRK4}, p, "ilqr", {}, Initialization::kTask);
  const SolveReport continued =
      SolveWithInitialization("pendulum", {100, Integrator::kRK4}, p, "ilqr", {}, Initialization::kContinuation);
  ASSERT_EQ(plain.status, SolveStatus::kConverged);
  ASSERT_EQ(continued.status, SolveStatus::kConverged) << continued.reason;
  EXPECT_NE(continued.reason.find("[continuation by refinement T=50: converged in "), std::string::npos) << continued.reason;
  EXPECT_EQ(continued.history.back().iteration, continued.iterations);
  EXPECT_NEAR(continued.cost, plain.cost, 1e-8 * plain.cost);
}

TEST(Cli, ContinuationKeepsSingleShootingOnTheCoarseGridsSwingUp) {
  // Cart-pole at T = 800 by continuation from T = 50. Single shooting ignored the state guess,
  // so the open-loop rollout of the resampled controls fell off the coarse swing-up and DDP
  // ended in another minimum (J = 14.58 against 6.806, 341 iterations); the tracked start keeps it.
  const tasks::TaskInfo& task = tasks::FindTask("cartpole");
  const Problem p = task.make({800, Integrator::kRK4});
  const SolveReport plain = SolveWithInitialization("cartpole", {800, Integrator::kRK4}, p, "ddp", {}, Initialization::kTask);
  const SolveReport continued =
      SolveWithInitialization("cartpole", {800, Integrator::kRK4}, p, "ddp", {}, Initialization::kContinuation);
  ASSERT_EQ(plain.status, SolveStatus::kConverged) << plain.reason;
  ASSERT_EQ(continued.status, SolveStatus::kConverged) << continued.reason;
  EXPECT_NE(continued.reason.find("(start: the state guess tracked"), std::string::npos) << continued.reason;
  EXPECT_NEAR(continued.cost, plain.cost, 1e-6 * plain.cost);
  std::printf("cartpole T=800 ddp: plain %d iterations, continuation %d (J %.10g, %.10g)\n", plain.iterations,
              continued.iterations, plain.cost, continued.cost);
}

TEST(Cli, ExtensionKeepsTheShortSolutionAndHoldsItsEndWithAnLqTail) {
  // cartpole_long has a fixed step: a 50-stage swing-up (2.5 s) seeds the 100-stage problem.
  const tasks::TaskInfo& task = tasks::FindTask("cartpole_long");
  ASSERT_TRUE(task.fixed_time_step);
  const Problem shorter = task.make({50, Integrator::kRK4}), longer = task.make({100, Integrator::kRK4});
  EXPECT_DOUBLE_EQ(shorter.time_step(), longer.time_step());
  const SolveReport up = RunSolver("ilqr", shorter, {});
  ASSERT_EQ(up.status, SolveStatus::kConverged) << up.reason;
  ASSERT_LT(up.states.col(50).norm(), 0.2) << "the short swing-up should end near upright";
  const Problem seeded = ExtendedStart(longer, up);
  const Matrix& U = seeded.initial_controls();
  const Matrix& X = seeded.initial_states();
  ASSERT_EQ(U.cols(), 100);
  ASSERT_EQ(X.cols(), 101);
  EXPECT_EQ(U.leftCols(50), up.controls);
  EXPECT_EQ(X.leftCols(51), up.states);
  // The tail is a rollout of its controls ...
  Vector next(4);
  for (int t = 50; t < 100; ++t) {
    longer.dynamics(t).Evaluate(X.col(t), U.col(t), seeded.nominal_theta(), next);
    EXPECT_LT((next - X.col(t + 1)).norm(), 1e-12) << "stage " << t;
  }
  // ... whose feedback keeps the pole up for the new 2.5 s; holding the last control open loop
  // lets it fall (the upright pole is unstable).
  double tail_angle = 0.0, open_loop_angle = 0.0;
  Vector x = up.states.col(50);
  for (int t = 50; t < 100; ++t) {
    tail_angle = std::max(tail_angle, std::abs(X(1, t + 1)));
    longer.dynamics(t).Evaluate(x, up.controls.col(49), seeded.nominal_theta(), next);
    x = next;
    open_loop_angle = std::max(open_loop_angle, std::abs(x(1)));
  }
  EXPECT_LT(tail_angle, 0.2);
  EXPECT_GT(open_loop_angle, 1.0);
  // Seeded this way the longer problem takes a fraction of the iterations it takes from u = 0
  // (23 against 137), to the same optimum.
  const SolveReport extended = RunSolver("ilqr", seeded, {}), from_zero = RunSolver("ilqr", longer, {});
  ASSERT_EQ(extended.status, SolveStatus::kConverged) << extended.reason;
  ASSERT_EQ(from_zero.status, SolveStatus::kConverged) << from_zero.reason;
  EXPECT_NEAR(extended.cost, from_zero.cost, 1e-8 * from_zero.cost);
  EXPECT_LT(3 * extended.iterations, from_zero.iterations);
  EXPECT_THROW(ExtendedStart(shorter, up), InvalidProblemError);  // not longer
}

TEST(Cli, ExtensionSolvesTheLongHorizonWhereTheTasksGuessTakesHundreds) {
  // cartpole_long at T = 400 (20 s): from u = 0 the swing-up appears at the end of the horizon and
  // moves earlier by about a stage per iteration (DDP stops at its 500 iterations, the SQP needs
  // 425); by extension from T = 50 DDP converges in about 110, the SQP in about 45, at the optimum
  // iLQR reaches from u = 0 in 434 (an independent path to the same J).
  const tasks::TaskInfo& task = tasks::FindTask("cartpole_long");
  const tasks::TaskOptions options{400, Integrator::kRK4};
  const Problem p = task.make(options);
  const SolveReport reference = SolveWithInitialization("cartpole_long", options, p, "ilqr", {}, Initialization::kTask);
  ASSERT_EQ(reference.status, SolveStatus::kConverged) << reference.reason;
  for (const std::string solver : {"ddp", "sqp-fixed-theta"}) {
    const SolveReport extended = SolveWithInitialization("cartpole_long", options, p, solver, {}, Initialization::kContinuation);
    ASSERT_EQ(extended.status, SolveStatus::kConverged) << solver << ": " << extended.reason;
    EXPECT_NE(extended.reason.find("[continuation by extension T=50: converged in "), std::string::npos) << extended.reason;
    EXPECT_NEAR(extended.cost, reference.cost, 1e-6 * reference.cost) << solver;
    EXPECT_LT(extended.iterations, 200) << solver;
    std::printf("cartpole_long T=400 %s: by extension %d iterations, J %.10g (iLQR from u = 0: %d, J %.10g)\n",
                solver.c_str(), extended.iterations, extended.cost, reference.iterations, reference.cost);
  }
}

std::string TempPath(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/ocpbench_cli_test_" + std::to_string(::getpid()) + "_" + name;
}

TEST(Cli, ConcurrentRunsShareAnOutputFolderTheyCreate) {
  // The shards of a Slurm array start together and each checks its outputs, creating the
  // results folder if it is missing; the one that loses the race must not fail (it did: "cannot
  // create the folder", one shard of four lost in a CI run).
  const std::string base = TempPath("race");
  for (int round = 0; round < 40; ++round) {
    const std::string folder = base + "/" + std::to_string(round) + "/results";
    std::atomic<int> ready{0};
    std::atomic<int> failures{0};
    std::vector<std::thread> shards;
    for (int shard = 0; shard < 4; ++shard) {
      shards.emplace_back([&, shard] {
        ready.fetch_add(1);
        while (ready.load() < 4) {
        }
        try {
          CheckOutputPaths({folder + "/tiny.shard" + std::to_string(shard) + "of4.csv"});
        } catch (const std::exception&) {
          failures.fetch_add(1);
        }
      });
    }
    for (std::thread& t : shards) t.join();
    ASSERT_EQ(failures.load(), 0) << "round " << round;
  }
  std::filesystem::remove_all(base);
}

bool IsNumberOrEmpty(const std::string& s) {
  if (s.empty() || s == "nan" || s == "inf" || s == "-inf") return true;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return *end == '\0';
}

TEST(Cli, TinyPlanEndToEndAndShardMerge) {
  BenchmarkPlan plan = PlanWith(
      "  - task: lqr\n    horizons: [10, 20]\n    solvers: [ddp, ilqr, sqp]\n"
      "  - task: pendulum\n    horizon: 20\n    solvers: [ilqr, ipopt-fixed-theta]\n    set: [ipopt-fixed-theta.tolerance=1e-9]\n");
  plan.repeats = 2;
  plan.warmup = false;
  plan.output = TempPath("all.csv");
  plan.history = TempPath("history.csv");
  const auto cases = ExpandPlan(plan);
  const RunOutput all = RunPlan(plan, cases, true);
  ASSERT_EQ(all.rows.size(), 2u * cases.size());

  const auto rows = ReadResultCsv(plan.output);
  ASSERT_EQ(rows.size(), all.rows.size());
  for (const ResultRow& r : rows) {
    for (const char* column : {"horizon", "nx", "nu", "np", "repeat", "iterations", "cost", "cost_gap", "max_defect",
                               "stationarity", "wall_ms", "derivatives_ms"})
      EXPECT_TRUE(IsNumberOrEmpty(r.at(column))) << column << " = '" << r.at(column) << "'";
    EXPECT_EQ(r.at("status"), "converged") << r.at("task") << " " << r.at("solver");
    EXPECT_FALSE(r.at("git_revision").empty());
    // Every row gets the same optimality check, whatever its solver (ocp/kkt_residual.h).
    ASSERT_FALSE(r.at("kkt_error").empty()) << r.at("task") << " " << r.at("solver");
    EXPECT_LT(std::stod(r.at("kkt_error")), 1e-6) << r.at("task") << " " << r.at("solver");
  }
  // The best cost of each group has gap 0; the pendulum's Ipopt row carries its setting.
  bool zero_gap = false, variant = false;
  for (const ResultRow& r : rows) {
    zero_gap = zero_gap || r.at("cost_gap") == "0";
    variant = variant || r.at("variant") == "tolerance=1e-9";
  }
  EXPECT_TRUE(zero_gap);
  EXPECT_TRUE(variant);

  // Two shards, merged, give the same rows (time columns aside), the plan's identity included.
  std::vector<std::string> shard_files;
  for (int k = 0; k < 2; ++k) {
    BenchmarkPlan part = plan;
    part.output = TempPath("shard" + std::to_string(k) + ".csv");
    part.history.clear();
    const ShardIdentity identity = IdentityOf(cases, plan, {k, 2});
    RunPlan(part, SelectShard(cases, {k, 2}), true, &identity);
    shard_files.push_back(part.output);
  }
  const std::vector<ResultRow> merged = MergeResultTables(shard_files, TempPath("merged.csv"), {});
  for (const std::string& f : shard_files) std::remove(f.c_str());
  for (const char* f : {"merged.csv", "merged_summary.csv", "merged_summary.md"}) std::remove(TempPath(f).c_str());
  ASSERT_EQ(merged.size(), rows.size());
  const std::set<std::string> timing = {"wall_ms", "ms_per_iteration", "derivatives_ms", "backward_ms", "forward_ms",
                                        "date"};
  for (size_t i = 0; i < rows.size(); ++i) {
    for (size_t j = 0; j < ResultColumns().size(); ++j) {
      if (timing.count(ResultColumns()[j])) continue;
      EXPECT_EQ(merged[i].fields[j], rows[i].fields[j]) << "row " << i << " column " << ResultColumns()[j];
    }
  }
  std::remove(plan.output.c_str());
  std::remove(plan.history.c_str());
}

TEST(Cli, CsvRoundTripsQuotedFields) {
  EXPECT_EQ(SplitCsvLine("a,\"b,c\",\"d\"\"e\",,f"), (std::vector<std::string>{"a", "b,c", "d\"e", "", "f"}));
  EXPECT_NE(ErrorOf([] { ReadResultCsv("/nonexistent/x.csv"); }).find("cannot read"), std::string::npos);
  BenchmarkPlan plan = PlanWith("  - task: lqr\n    solvers: [ddp]\n");
  plan.output = "/etc/hostname/dir/x.csv";  // under a file: no folder can be made there
  EXPECT_NE(ErrorOf([&] { RunPlan(plan, ExpandPlan(plan), true); }).find("cannot create the folder"), std::string::npos);
}

}  // namespace
}  // namespace ocp::bench
