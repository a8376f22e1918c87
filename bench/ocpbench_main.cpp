// ocpbench: the command-line front end.
//   ocpbench list                       tasks with their dimensions and default horizon
//   ocpbench check --task NAME          derivative check of the task against finite differences
//   ocpbench solve --task NAME --solver ddp|ilqr|pddp|pddp-gn[-al]|ipopt|sqp[-fixed-theta] [--horizon T] [--full]
//                                       solve once and print the solver's report
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <random>

#include "ddp/augmented_lagrangian.h"
#include "ddp/pddp_solver.h"
#include "ipopt/ipopt_solver.h"
#include "sqp/sqp_solver.h"
#include "ocp/derivative_check.h"
#include "problems/registry.h"

namespace {

int ListTasks() {
  std::printf("%-28s %4s %4s %4s %6s %8s  %s\n", "task", "nx", "nu", "np", "T", "dt[s]", "description");
  for (const auto& task : ocp::tasks::AllTasks()) {
    const ocp::Problem p = task.make({});
    std::printf("%-28s %4d %4d %4d %6d %8.4f  %s\n", task.name.c_str(), p.nx(), p.nu(), p.np(), p.horizon(),
                p.time_step(), task.description.c_str());
  }
  return 0;
}

int CheckTask(const std::string& name, const std::string& integrator) {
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
  const auto dyn = ocp::CheckDynamicsDerivatives(p.dynamics(0), x, u, theta, lambda, steps);
  const auto stage = ocp::CheckCostDerivatives(p.stage_cost(0), x, u, theta, steps);
  const auto terminal =
      ocp::CheckCostDerivatives(p.terminal_cost(), x, ocp::Vector(), theta, ocp::ParameterScaledSteps(p.nx(), theta));
  std::printf("%s (%s): dynamics %s\n  stage cost %s\n  terminal cost %s\n", name.c_str(), integrator.c_str(),
              dyn.Summary().c_str(), stage.Summary().c_str(), terminal.Summary().c_str());
  const bool ok = dyn.first_order_error < 1e-6 && dyn.second_order_error < 1e-4 && stage.first_order_error < 1e-6 &&
                  stage.second_order_error < 1e-4 && terminal.first_order_error < 1e-6 &&
                  terminal.second_order_error < 1e-4;
  return ok ? 0 : 1;
}

// Returns 0 if the solve's result is usable, 1 otherwise.
int SolveTask(const std::string& name, const std::string& solver, int horizon, bool full_report) {
  const ocp::Problem p = ocp::tasks::FindTask(name).make({horizon});
  ocp::SolveReport r;
  if (solver == "ipopt" || solver == "ipopt-fixed-theta") {
    ocp::IpoptOptions options;
    options.optimize_parameters = solver == "ipopt";
    r = ocp::IpoptSolver(p, options).Solve();
  } else if (solver == "sqp" || solver == "sqp-fixed-theta") {
    ocp::SqpOptions options;
    options.optimize_parameters = solver == "sqp";
    r = ocp::SqpSolver(p, options).Solve();
  } else {
    // The DDP family; a "-al" suffix wraps it in the augmented-Lagrangian loop.
    const bool al = solver.size() > 3 && solver.compare(solver.size() - 3, 3, "-al") == 0;
    const std::string base = al ? solver.substr(0, solver.size() - 3) : solver;
    ocp::PddpOptions options;
    if (base == "ddp" || base == "ilqr") {
      options.optimize_parameters = false;
    } else if (base != "pddp" && base != "pddp-gn") {
      throw std::invalid_argument("unknown solver '" + solver +
                                  "' (known: ddp, ilqr, pddp, pddp-gn, each also with -al, ipopt, ipopt-fixed-theta, "
                                  "sqp, sqp-fixed-theta)");
    }
    if (base == "ilqr" || base == "pddp-gn") options.second_order = ocp::PddpOptions::SecondOrder::kGaussNewton;
    if (al) {
      ocp::AugmentedLagrangianOptions al_options;
      al_options.inner = options;
      r = ocp::AugmentedLagrangianSolver(p, al_options).Solve();
    } else {
      r = ocp::PddpSolver(p, options).Solve();
    }
  }
  std::printf("%s T=%d: %s\n", name.c_str(), p.horizon(), full_report ? r.FullReport().c_str() : r.BriefReport().c_str());
  return r.usable() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ocpbench: PDDP against interior-point, SQP and least-squares baselines"};
  app.require_subcommand(1);
  auto* list = app.add_subcommand("list", "list the built-in tasks");
  auto* check = app.add_subcommand("check", "check a task's derivatives against finite differences");
  std::string task = "cartpole", integrator = "rk4";
  check->add_option("--task", task, "task name (see `ocpbench list`)")->capture_default_str();
  check->add_option("--integrator", integrator, "euler or rk4")->capture_default_str();
  auto* solve = app.add_subcommand("solve", "solve a task once and print the report");
  std::string solver = "ddp";
  int horizon = 0;
  bool full_report = false;
  solve->add_option("--task", task, "task name (see `ocpbench list`)")->capture_default_str();
  solve->add_option("--solver", solver, "ddp, ilqr, pddp, pddp-gn (each also -al: augmented Lagrangian), ipopt[-fixed-theta], sqp[-fixed-theta]")->capture_default_str();
  solve->add_option("--horizon", horizon, "number of stages T (0: the task's default)")->capture_default_str();
  solve->add_flag("--full", full_report, "print the full report with the iteration log");
  CLI11_PARSE(app, argc, argv);
  try {
    if (*list) return ListTasks();
    if (*check) return CheckTask(task, integrator);
    if (*solve) return SolveTask(task, solver, horizon, full_report);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ocpbench: %s\n", e.what());
    return 2;
  }
  return 0;
}
