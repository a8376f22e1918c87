// ocpbench: the command-line front end. Exit codes: 0 success; 1 a `solve` whose result is not
// usable; 2 bad input (unknown task, solver or option, bad value, malformed plan, shard out of
// range, unwritable or doubly named output), with a one-line reason on stderr; 128 + the signal
// when SIGINT / SIGTERM stopped a `run` or `plan` (the finished rows are written). `run` and
// `plan` exit 0 when their tables are written, whatever the solvers' statuses (those are
// results, in the status column). Tables are replaced only when complete (atomic_file.h).
//
//   ocpbench list                                  tasks (nx, nu, np, default T) and solvers (form)
//   ocpbench check --task NAME                     derivatives of the task against finite differences
//   ocpbench solve --task NAME --solver NAME [--horizon T] [--set solver.option=value ...] [--full]
//                  [--init task|continuation]
//   ocpbench run --task a,b --solver x,y [--horizon 50,100] [--repeats 5] --out results/x.csv
//                [--history h.csv] [--trajectories t.csv] [--set solver.option=value ...]
//                [--integrator rk4] [--init task|continuation] [--shard K/N] [--no-warmup] [-q]
//   ocpbench plan bench/plans/default.yaml [--shard K/N] [--resume] [-q]
//   ocpbench plan bench/plans/default.yaml --count  the number of cases (the most shards)
//   ocpbench merge a.csv b.csv ... -o all.csv      result tables, or history / trajectory tables
//   ocpbench merge --plan PLAN --shards N          all of a plan's shard files (shard_merge.h)
//   ocpbench converge --task NAME --solver NAME --horizons 25,50,100,200 [--out c.csv]
//                [--set ...] [--integrator rk4]   observed order and Richardson extrapolation
//                                                 (convergence_study.h); exit 1 if a solve failed
//
// With --shard K/N (N > 1) the output names get ".shardKofN" before their extension, so the N
// array jobs of a sweep write distinct files for `merge`.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "cli/atomic_file.h"
#include "cli/benchmark_plan.h"
#include "cli/convergence_study.h"
#include "cli/initialization.h"
#include "cli/plan_runner.h"
#include "cli/results_csv.h"
#include "cli/shard_merge.h"
#include "ocp/derivative_check.h"
#include "ocp/integration_error.h"
#include "problems/ant.h"
#include "problems/registry.h"
#include "solver_registry.h"

namespace {

using ocp::bench::BenchmarkPlan;
using ocp::bench::PlanError;

int List() {
  std::printf("tasks:\n  %-28s %4s %4s %4s %6s  %s\n", "name", "nx", "nu", "np", "T", "description");
  for (const auto& task : ocp::tasks::AllTasks()) {
    const ocp::Problem p = task.make({});
    std::printf("  %-28s %4d %4d %4d %6d  %s\n", task.name.c_str(), p.nx(), p.nu(), p.np(), p.horizon(),
                task.description.c_str());
  }
  std::printf("solvers:\n  %-20s %-14s %s\n", "name", "form", "description");
  for (const auto& s : ocp::AllSolvers())
    std::printf("  %-20s %-14s %s\n", s.name.c_str(), s.form.c_str(), s.description.c_str());
  return 0;
}

int Check(const std::string& name, const std::string& integrator) {
  const ocp::Problem p = ocp::tasks::FindTask(name).make({0, ocp::ParseIntegrator(integrator)});
  ocp::Vector x0(p.nx());
  p.InitialState(p.nominal_theta(), x0);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const ocp::Vector x = x0 + ocp::Vector::NullaryExpr(p.nx(), [&] { return unit(rng); });
  const ocp::Vector u = p.initial_controls().col(0);
  const ocp::Vector lambda = ocp::Vector::NullaryExpr(p.nx(), [&] { return unit(rng); });
  const ocp::Vector& theta = p.nominal_theta();
  const auto steps = ocp::ParameterScaledSteps(p.nx() + p.nu(), theta);
  // Each model of stage 0 and the terminal ones, with its name; all must pass.
  std::vector<std::pair<std::string, ocp::DerivativeCheckResult>> checks;
  checks.emplace_back("dynamics", ocp::CheckDynamicsDerivatives(p.dynamics(0), x, u, theta, lambda, steps));
  checks.emplace_back("stage cost", ocp::CheckCostDerivatives(p.stage_cost(0), x, u, theta, steps));
  checks.emplace_back("terminal cost", ocp::CheckCostDerivatives(p.terminal_cost(), x, ocp::Vector(), theta,
                                                                 ocp::ParameterScaledSteps(p.nx(), theta)));
  if (const ocp::ConstraintModel* path = p.path_constraint(0)) {
    const ocp::Vector weights = ocp::Vector::NullaryExpr(path->nc(), [&] { return unit(rng); });
    checks.emplace_back("path constraint", ocp::CheckConstraintDerivatives(*path, x, u, theta, weights, steps));
  }
  if (p.has_terminal_constraint()) {
    const ocp::Vector weights = ocp::Vector::NullaryExpr(p.num_terminal_constraints(), [&] { return unit(rng); });
    checks.emplace_back("terminal constraint",
                        ocp::CheckConstraintDerivatives(p.terminal_constraint(), x, ocp::Vector(), theta, weights,
                                                        ocp::ParameterScaledSteps(p.nx(), theta)));
  }
  if (const ocp::ConstraintModel* h = p.terminal_inequality()) {
    const ocp::Vector weights = ocp::Vector::NullaryExpr(h->nc(), [&] { return unit(rng); });
    checks.emplace_back("terminal inequality", ocp::CheckConstraintDerivatives(*h, x, ocp::Vector(), theta, weights,
                                                                               ocp::ParameterScaledSteps(p.nx(), theta)));
  }
  std::printf("%s (%s):\n", name.c_str(), integrator.c_str());
  bool ok = true;
  for (const auto& [model, result] : checks) {
    std::printf("  %-20s %s\n", model.c_str(), result.Summary().c_str());
    ok = ok && result.first_order_error < 1e-6 && result.second_order_error < 1e-4;
  }
  return ok ? 0 : 1;
}

// "solver.option=value" settings for one solver; others are an error (solve runs one solver).
ocp::SolverSettings SettingsFor(const std::string& solver, const std::vector<std::string>& sets) {
  ocp::SolverSettings settings;
  for (const std::string& text : sets) {
    const auto [name, setting] = ocp::bench::ParseSetting(text);
    if (name != solver) throw PlanError("setting '" + text + "' names solver " + name + ", not " + solver);
    settings[setting.first] = setting.second;
  }
  return settings;
}

int Solve(const std::string& task, const std::string& solver, int horizon, const std::vector<std::string>& sets,
          const std::string& init_text, bool full_report) {
  if (horizon < 0 || horizon > ocp::bench::kMaxHorizon)
    throw PlanError("--horizon: " + std::to_string(horizon) + " is not in [0, " + std::to_string(ocp::bench::kMaxHorizon) + "]");
  const ocp::SolverSettings settings = SettingsFor(solver, sets);  // checked before the task is built
  const ocp::bench::Initialization init = ocp::bench::ParseInitialization(init_text);
  const ocp::tasks::TaskOptions options{horizon};
  const ocp::Problem p = ocp::tasks::FindTask(task).make(options);
  // Under continuation the report is the strategy's (iterations summed, the levels in its reason).
  ocp::SolveReport r = ocp::bench::SolveWithInitialization(task, options, p, solver, settings, init);
  if (const std::string warnings = ocp::tasks::TakeMujocoWarnings(); !warnings.empty()) r.reason += "; " + warnings;
  std::printf("%s T=%d: %s\n", task.c_str(), p.horizon(), full_report ? r.FullReport().c_str() : r.BriefReport().c_str());
  if (full_report) {  // whether the answer is the continuous problem's (ocp/integration_error.h)
    const ocp::IntegrationError e = ocp::ComputeIntegrationError(p, r.states, r.controls, r.theta);
    if (!e.computed) {
      std::printf("  integration error: not computed (%s)\n", e.reason.c_str());
    } else {
      const bool artefact = e.error > ocp::bench::kIntegrationErrorArtefact;
      std::printf("  integration error: %.3g at stage %d, state '%s' (each stage against 16x finer steps)", e.error, e.stage,
                  p.state_name(e.state).c_str());
      if (artefact)
        std::printf(": above %g, a discretisation artefact, not the continuous problem's answer",
                    ocp::bench::kIntegrationErrorArtefact);
      std::printf("\n");
    }
  }
  return r.usable() ? 0 : 1;
}

std::string ShardedName(const std::string& path, const ocp::bench::Shard& shard) {
  if (path.empty() || shard.count == 1) return path;
  const size_t dot = path.find_last_of('.'), slash = path.find_last_of('/');
  const std::string tag = ".shard" + std::to_string(shard.index) + "of" + std::to_string(shard.count);
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + tag;
  return path.substr(0, dot) + tag + path.substr(dot);
}

int RunPlan(BenchmarkPlan plan, const std::string& shard_text, bool quiet, bool resume) {
  plan.resume = resume;
  const ocp::bench::Shard shard = ocp::bench::ParseShard(shard_text.empty() ? "0/1" : shard_text);
  plan.output = ShardedName(plan.output, shard);
  plan.history = ShardedName(plan.history, shard);
  plan.trajectories = ShardedName(plan.trajectories, shard);
  const auto all = ocp::bench::ExpandPlan(plan);
  // More shards than cases would leave header-only shards that look like finished ones.
  if (shard.count > static_cast<int>(all.size()))
    throw PlanError("--shard " + shard_text + ": the plan has " + std::to_string(all.size()) + " case(s), so at most " +
                    std::to_string(all.size()) + " shards (`ocpbench plan PLAN --count` prints it)");
  const auto cases = ocp::bench::SelectShard(all, shard);
  const ocp::bench::ShardIdentity identity = ocp::bench::IdentityOf(all, plan, shard);
  if (plan.output.empty())
    throw PlanError((plan.source.empty() ? std::string("the plan") : plan.source) + " has no output file");
  ocp::bench::RequireRegularFile(plan.output, "output");
  const std::string base = ocp::bench::SummaryBase(plan.output);
  ocp::bench::CheckOutputPaths(
      {plan.output, plan.history, plan.trajectories, base + "_summary.csv", base + "_summary.md"});
  if (!quiet)
    std::fprintf(stderr, "plan %s (%s): %zu of %zu cases (shard %d/%d), %d repeats%s\n", plan.name.c_str(),
                 identity.plan_hash.c_str(), cases.size(), all.size(), shard.index, shard.count, plan.repeats,
                 plan.warmup ? " after a warm-up" : "");
  const auto output = ocp::bench::RunPlan(plan, cases, quiet, &identity);
  ocp::bench::WriteSummary(output.rows, base + "_summary.csv", base + "_summary.md");
  if (output.interrupting_signal != 0) {
    std::fprintf(stderr,
                 "ocpbench: interrupted by signal %d after %d of %d cases; wrote the %zu finished rows to %s and "
                 "%s_summary.{csv,md}\n",
                 output.interrupting_signal, output.cases_run, output.cases_total, output.rows.size(),
                 plan.output.c_str(), base.c_str());
    return 128 + output.interrupting_signal;
  }
  if (!quiet)
    std::fprintf(stderr, "wrote %s (%zu rows, %d not usable) and %s_summary.{csv,md}\n", plan.output.c_str(),
                 output.rows.size(), output.unusable, base.c_str());
  return 0;
}

// "a,b,c" → {a, b, c}; an empty list or an empty item (",", "a,,b", "a,") is an error naming
// the option (it was read as "nothing" and gave a header-only table with exit 0).
std::vector<std::string> SplitCommas(const std::string& text, const std::string& option) {
  std::vector<std::string> items;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) throw PlanError(option + ": empty item in '" + text.substr(0, 80) + "'");
    items.push_back(item);
  }
  if (items.empty() || text.back() == ',') throw PlanError(option + ": empty item in '" + text.substr(0, 80) + "'");
  return items;
}

// Joins result tables (shard_merge.h has the checks), or history / trajectory tables when
// the first input is one. With a plan and a shard count, the inputs are that plan's shard
// files and every table the plan writes is merged into the plan's own output names.
int Merge(std::vector<std::string> inputs, std::string output, const std::string& plan_path, int shards,
          bool replace_duplicates) {
  ocp::bench::MergeOptions options;
  options.replace_duplicates = replace_duplicates;
  if (!plan_path.empty()) {
    if (!inputs.empty()) throw PlanError("merge: give either input files or --plan with --shards, not both");
    if (shards < 1) throw PlanError("merge --plan: --shards N (the N the shards ran with) is required");
    const BenchmarkPlan plan = ocp::bench::LoadPlan(plan_path);
    const auto all = ocp::bench::ExpandPlan(plan);
    if (shards > static_cast<int>(all.size()))
      throw PlanError("merge --plan: " + plan_path + " has " + std::to_string(all.size()) + " case(s), not " +
                      std::to_string(shards) + " shards");
    if (plan.output.empty()) throw PlanError(plan_path + " has no output file");
    options.expected_plan_hash = ocp::bench::IdentityOf(all, plan, {}).plan_hash;
    if (output.empty()) output = plan.output;
    auto shard_files = [&](const std::string& path) {
      std::vector<std::string> files;
      for (int k = 0; k < shards; ++k) {
        files.push_back(ShardedName(path, {k, shards}));
        if (!std::filesystem::exists(files.back()))
          throw PlanError("shard " + std::to_string(k) + " of " + std::to_string(shards) + ": '" + files.back() +
                          "' does not exist (never ran, or still pending?)");
      }
      return files;
    };
    const auto rows = ocp::bench::MergeResultTables(shard_files(plan.output), output, options);
    std::fprintf(stderr, "merged %d shards of plan %s (%s): %zu rows into %s\n", shards, plan.name.c_str(),
                 options.expected_plan_hash.c_str(), rows.size(), output.c_str());
    for (const std::string* detail : {&plan.history, &plan.trajectories}) {
      if (detail->empty()) continue;
      const size_t n = ocp::bench::MergeDetailTables(shard_files(*detail), *detail);
      std::fprintf(stderr, "merged %d shards: %zu rows into %s\n", shards, n, detail->c_str());
    }
    return 0;
  }
  if (inputs.empty()) throw PlanError("merge: no inputs (files, or --plan PLAN --shards N)");
  if (output.empty()) throw PlanError("merge: --out is required with input files");
  std::string header;
  std::getline(std::ifstream(inputs.front()), header);
  if (header.rfind("task,horizon,integrator,solver,variant,", 0) == 0) {  // history or trajectories
    const size_t n = ocp::bench::MergeDetailTables(inputs, output);
    std::fprintf(stderr, "merged %zu files, %zu rows into %s\n", inputs.size(), n, output.c_str());
    return 0;
  }
  const auto rows = ocp::bench::MergeResultTables(inputs, output, options);
  std::fprintf(stderr, "merged %zu files, %zu rows into %s\n", inputs.size(), rows.size(), output.c_str());
  return 0;
}

// Comma-separated horizons, each a non-negative integer up to kMaxHorizon.
std::vector<int> ParseHorizons(const std::string& text, const std::string& option) {
  std::vector<int> horizons;
  for (const std::string& h : SplitCommas(text, option)) {
    try {
      size_t used = 0;
      horizons.push_back(std::stoi(h, &used));
      if (used != h.size() || horizons.back() < 0) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw PlanError(option + ": '" + h.substr(0, 40) + "' is not a non-negative integer");
    }
    if (horizons.back() > ocp::bench::kMaxHorizon)
      throw PlanError(option + ": " + h + " stages is more than " + std::to_string(ocp::bench::kMaxHorizon));
  }
  return horizons;
}

int Convergence(const std::string& task, const std::string& solver, const std::string& horizons_text,
                const std::vector<std::string>& sets, const std::string& integrator, const std::string& out) {
  const std::vector<int> horizons = ParseHorizons(horizons_text, "--horizons");
  const ocp::SolverSettings settings = SettingsFor(solver, sets);
  const ocp::Integrator rule = ocp::ParseIntegrator(integrator);
  if (!out.empty()) {
    ocp::bench::CheckOutputPaths({out});
    ocp::bench::RequireRegularFile(out, "--out");
  }
  const ocp::bench::ConvergenceStudy study = ocp::bench::StudyConvergence(task, solver, horizons, settings, rule);
  std::printf("%s", study.Text().c_str());
  if (!out.empty()) {
    ocp::bench::AtomicFile file(out);
    file.stream() << study.Csv();
    file.Commit();
  }
  for (const auto& row : study.rows)
    if (row.status != ocp::SolveStatus::kConverged) return 1;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ocpbench: PDDP against interior-point, SQP, reduced-space and bilevel baselines"};
  app.require_subcommand(1);
  auto* list = app.add_subcommand("list", "list the built-in tasks and solvers");

  auto* check = app.add_subcommand("check", "check a task's derivatives against finite differences");
  std::string task = "cartpole", integrator = "rk4", init = "task";
  check->add_option("--task", task, "task name (see `ocpbench list`)")->capture_default_str();
  check->add_option("--integrator", integrator, "euler or rk4")->capture_default_str();

  auto* solve = app.add_subcommand("solve", "solve a task once and print the report");
  std::string solver = "ddp";
  int horizon = 0;
  bool full_report = false;
  std::vector<std::string> sets;
  solve->add_option("--task", task, "task name (see `ocpbench list`)")->capture_default_str();
  solve->add_option("--solver", solver, "solver name (see `ocpbench list`)")->capture_default_str();
  solve->add_option("--horizon", horizon, "number of stages T (0: the task's default)")->capture_default_str();
  solve->add_option("--set", sets, "solver.option=value (repeatable)");
  solve->add_flag("--full", full_report, "print the full report with the iteration log");
  solve->add_option("--init", init, "initialisation strategy: task (the task's guess) or continuation (shorter horizons first)")
      ->capture_default_str();

  auto* run = app.add_subcommand("run", "run tasks x solvers x horizons with repeats into a CSV");
  std::string tasks_text, solvers_text, horizons_text, out, history, trajectories, shard;
  int repeats = 3;
  bool no_warmup = false, quiet = false;
  run->add_option("--task", tasks_text, "comma-separated task names")->required();
  run->add_option("--solver", solvers_text, "comma-separated solver names")->required();
  run->add_option("--horizon", horizons_text, "comma-separated horizons (default: each task's)");
  run->add_option("--repeats", repeats, "timed runs per case (1 to 1000)")->capture_default_str()->check(CLI::Range(1, 1000));
  run->add_option("--out", out, "result CSV")->required();
  run->add_option("--history", history, "per-iteration CSV (optional)");
  run->add_option("--trajectories", trajectories, "states/controls CSV (optional)");
  run->add_option("--set", sets, "solver.option=value (repeatable)");
  run->add_option("--integrator", integrator, "euler or rk4")->capture_default_str();
  run->add_option("--init", init, "initialisation strategy: task (the task's guess) or continuation (shorter horizons first)")
      ->capture_default_str();
  run->add_option("--shard", shard, "K/N: run the K-th of N slices");
  run->add_flag("--no-warmup", no_warmup, "skip the untimed warm-up solve");
  run->add_flag("-q,--quiet", quiet, "no progress on stderr");
  bool resume = false;
  run->add_flag("--resume", resume, "keep the rows already in --out and run only the missing repeats");

  auto* plan_cmd = app.add_subcommand("plan", "run a benchmark plan file (bench/plans/*.yaml)");
  std::string plan_path;
  plan_cmd->add_option("file", plan_path, "plan file")->required();
  plan_cmd->add_option("--shard", shard, "K/N: run the K-th of N slices");
  plan_cmd->add_flag("-q,--quiet", quiet, "no progress on stderr");
  plan_cmd->add_flag("--resume", resume, "keep the rows already in the plan's output and run only the missing repeats");

  bool count = false;
  plan_cmd->add_flag("--count", count, "print the plan's number of cases (the most shards it takes) and exit");

  auto* merge = app.add_subcommand("merge", "merge result CSVs (e.g. shards) into one table");
  std::vector<std::string> inputs;
  std::string merge_plan;
  int merge_shards = 0;
  merge->add_option("inputs", inputs, "result CSVs, or history / trajectory CSVs");
  merge->add_option("-o,--out", out, "merged CSV (with --plan: default the plan's output)");
  merge->add_option("--plan", merge_plan, "merge this plan's shard files (its output, history, trajectories)");
  merge->add_option("--shards", merge_shards, "with --plan: the N the shards ran with");
  bool replace_duplicates = false;
  merge->add_flag("--replace-duplicates", replace_duplicates, "a case in two inputs: keep the later row (default: error)");

  auto* convergence = app.add_subcommand(
      "converge", "solve a task at several horizons: observed order and Richardson extrapolation of its cost");
  std::string study_horizons, study_out;
  convergence->add_option("--task", task, "task name (see `ocpbench list`)")->required();
  convergence->add_option("--solver", solver, "solver name (see `ocpbench list`)")->required();
  convergence->add_option("--horizons", study_horizons, "comma-separated horizons growing by one factor, e.g. 25,50,100,200")
      ->required();
  convergence->add_option("--set", sets, "solver.option=value (repeatable)");
  convergence->add_option("--integrator", integrator, "euler or rk4")->capture_default_str();
  convergence->add_option("--out", study_out, "CSV of the table (optional)");

  if (argc > 1 && argv[1][0] != '-') {  // CLI11 would only say "a subcommand is required"
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) known = known || sub->get_name() == argv[1];
    if (!known) {
      std::fprintf(stderr, "ocpbench: unknown command '%.60s' (known: list, check, solve, run, plan, merge, converge)\n", argv[1]);
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "ocpbench: %s (see --help)\n", e.what());
    return 2;
  }
  try {
    if (*list) return List();
    if (*check) return Check(task, integrator);
    if (*solve) return Solve(task, solver, horizon, sets, init, full_report);
    if (*run) {
      BenchmarkPlan plan;
      plan.name = "command-line";
      plan.repeats = repeats;
      plan.warmup = !no_warmup;
      plan.output = out;
      plan.history = history;
      plan.trajectories = trajectories;
      std::vector<int> horizons;
      if (run->count("--horizon") > 0) horizons = ParseHorizons(horizons_text, "--horizon");
      for (const std::string& t : SplitCommas(tasks_text, "--task")) {
        ocp::bench::PlanEntry entry;
        entry.task = t;
        entry.horizons = horizons;
        entry.solvers = SplitCommas(solvers_text, "--solver");
        entry.integrator = integrator;
        entry.init = init;
        for (const std::string& s : sets) {
          const auto setting = ocp::bench::ParseSetting(s);
          bool used = false;
          for (const auto& name : entry.solvers) used = used || name == setting.first;
          if (!used) throw PlanError("setting '" + s + "' names solver " + setting.first + ", which this run does not use");
          entry.settings.push_back(setting);
        }
        plan.runs.push_back(entry);
      }
      return RunPlan(plan, shard, quiet, resume);
    }
    if (*plan_cmd && count) {
      std::printf("%zu\n", ocp::bench::ExpandPlan(ocp::bench::LoadPlan(plan_path)).size());
      return 0;
    }
    if (*plan_cmd) return RunPlan(ocp::bench::LoadPlan(plan_path), shard, quiet, resume);
    if (*convergence) return Convergence(task, solver, study_horizons, sets, integrator, study_out);
    if (*merge) return Merge(inputs, out, merge_plan, merge_shards, replace_duplicates);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "ocpbench: out of memory (a horizon or plan too large for this machine?)\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ocpbench: %s\n", e.what());
    return 2;
  }
  return 0;
}
