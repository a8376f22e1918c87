// Closed-loop adaptive MPC: the four controllers on the cartpole scenario (solvers/mpc/
// cartpole_scenario.h) in four runs — noiseless, measurement noise σ = 0.01 (seed 1), a payload
// drop half-way, an unknown 2 N wind force on the cart (estimated as a fourth parameter) — on the quadrotor with an unknown payload (quadrotor_scenario.h) and, where MuJoCo
// is built in, on the ant with an unknown payload (ant_scenario.h). Variants: the scenario's
// planner budget (variant "full", up to its max_iterations per step) and, except on the ant, the
// real-time budgets of 1 and 3 DDP/PDDP iterations per step (variant "iterations=k": warm-started
// from the shifted previous plan and θ̂, the rest carried to the next step); on the ant (whose
// own budget is 3 iterations on 2 threads) the budget it had before, "iterations=10;threads=1";
// "full;mhe=cold": the two-stage controller with its MHE windows started cold; "open_loop": the
// wrong-model and oracle DDP plans made once over the whole run and run without feedback
// (RunOpenLoop; runs whose θ does not change); and where a scenario's joint PDDP plans from the
// measured state (the ant), "full;plan=window": the joint PDDP planning from its window's
// prediction instead (the seed's formulation).
// Written as
//   <dir>/adaptive_mpc.csv        run, controller, variant, success, closed-loop cost, final and
//                                 worst (second half) relative θ error, solve time per step
//                                 (median, 95th percentile, max) [ms], its estimation part
//                                 (median), the control rate 1 / p95 [Hz], estimator failures,
//                                 the estimation part's p95 [ms], the median Ceres iterations
//                                 per MHE window (two-stage controller), the planning part
//                                 (median of the step time less its estimation part) [ms]
//   <dir>/adaptive_mpc_trace.csv  run, controller, step, time, x, u, theta (space-separated
//                                 vectors), solve_ms, estimation_ms, status (variant "full"; and
//                                 "open_loop" as controller "<name> open loop")
// Plots: bench/plot_adaptive.py. Usage: adaptive_mpc_benchmark [dir, default results] [run name
// prefix: only those runs]
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "mpc/ant_scenario.h"
#include "mpc/cartpole_scenario.h"
#include "mpc/quadrotor_scenario.h"
#include "problems/ant.h"

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "results";
  const std::string only = argc > 2 ? argv[2] : "";
  std::ofstream table(dir + "/adaptive_mpc.csv"), trace(dir + "/adaptive_mpc_trace.csv");
  if (!table || !trace) {
    std::fprintf(stderr, "adaptive_mpc_benchmark: cannot write into %s\n", dir.c_str());
    return 2;
  }
  table << "run,controller,variant,success,cost,final_theta_error,theta_error_second_half,solve_ms_median,"
           "solve_ms_p95,solve_ms_max,estimation_ms_median,control_rate_hz,estimator_failures,estimation_ms_p95,"
           "estimator_iterations_median,planning_ms_median\n";
  trace << "run,controller,step,time,x,u,theta,solve_ms,estimation_ms,status\n";
  struct Run {
    std::string name;
    ocp::AdaptiveMpcScenario scenario;
  };
  ocp::CartpoleScenarioOptions noisy, drop, wind;
  noisy.measurement_noise = 0.01;
  drop.payload_drop = true;
  wind.wind_force = 2.0;
  std::vector<Run> runs = {{"cartpole_noiseless", ocp::MakeCartpoleAdaptiveScenario()},
                           {"cartpole_noise_0.01", ocp::MakeCartpoleAdaptiveScenario(noisy)},
                           {"cartpole_payload_drop", ocp::MakeCartpoleAdaptiveScenario(drop)},
                           {"cartpole_wind_2N", ocp::MakeCartpoleAdaptiveScenario(wind)},
                           {"quadrotor_payload", ocp::MakeQuadrotorAdaptiveScenario()}};
  if (ocp::tasks::HaveMujoco()) runs.push_back({"ant_payload", ocp::MakeAntAdaptiveScenario()});
  else std::fprintf(stderr, "adaptive_mpc_benchmark: no MuJoCo in this build, the ant run is left out\n");
  auto join = [](const ocp::Vector& v) {
    std::string text;
    for (int i = 0; i < v.size(); ++i) text += (i ? " " : "") + std::to_string(v[i]);
    return text;
  };
  for (const Run& run : runs) {
    if (run.name.rfind(only, 0) != 0) continue;
    // 0: the scenario's own planner budget. The ant: also the budget it had before the tangent
    // model (10 iterations per step on one thread), for the ratio of step times in one run.
    // cold_mhe: the two-stage controller once more with every MHE window started from its
    // measurements instead of the previous window's solution (the warm start's effect).
    // plan_from_window: the joint PDDP once more planning from its window's prediction of the
    // current state (the seed's formulation) where the scenario plans from the measurement.
    // open_loop: the fixed-model controllers' plans made once and run without feedback
    // (RunOpenLoop, at most kOpenLoopIterations DDP iterations): the seed's "executing plan on
    // true model".
    struct Budget {
      int iterations, threads;
      bool cold_mhe, plan_from_window = false, open_loop = false;
    };
    constexpr int kOpenLoopIterations = 500;
    std::vector<Budget> budgets = {{0, 0, false}, {0, 0, true}};
    // (a θ that changes during the run would fail the oracle's plan too)
    if (run.scenario.change_step < 0) budgets.push_back({0, 0, false, false, true});
    if (run.scenario.joint_plan_from_measurement) budgets.push_back({0, 0, false, true});
    if (run.name.rfind("ant", 0) != 0) budgets.insert(budgets.end(), {{1, 0, false}, {3, 0, false}});
    else budgets.push_back({10, 1, false});
    for (const Budget& budget : budgets) {
      ocp::AdaptiveMpcScenario scenario = run.scenario;
      if (budget.iterations > 0) scenario.planner.max_iterations = budget.iterations;
      if (budget.threads > 0) scenario.planner.threads = budget.threads;
      std::string variant = budget.iterations > 0 ? "iterations=" + std::to_string(budget.iterations) : "full";
      if (budget.threads > 0) variant += ";threads=" + std::to_string(budget.threads);
      if (budget.cold_mhe) {
        scenario.warm_start_estimator = false;
        variant += ";mhe=cold";
      }
      if (budget.plan_from_window) {
        scenario.joint_plan_from_measurement = false;
        variant += ";plan=window";
      }
      if (budget.open_loop) variant = "open_loop";
      for (auto controller : {ocp::AdaptiveController::kFixedWrong, ocp::AdaptiveController::kTwoStage,
                              ocp::AdaptiveController::kJoint, ocp::AdaptiveController::kOracle}) {
        const bool fixed_model =
            controller == ocp::AdaptiveController::kFixedWrong || controller == ocp::AdaptiveController::kOracle;
        if (budget.iterations > 0 && budget.threads == 0 && fixed_model)
          continue;  // the real-time budgets are for the adaptive controllers
        if (budget.cold_mhe && controller != ocp::AdaptiveController::kTwoStage) continue;
        if (budget.plan_from_window && controller != ocp::AdaptiveController::kJoint) continue;
        if (budget.open_loop && !fixed_model) continue;
        const ocp::ClosedLoopResult r = budget.open_loop
                                            ? ocp::RunOpenLoop(scenario, controller, kOpenLoopIterations)
                                            : ocp::RunClosedLoop(scenario, controller);
        std::printf("%-22s %-16s %-13s success %d  cost %9.3f  theta error final %.3g, 2nd half %.3g  solve ms "
                    "median %.2f p95 %.2f max %.1f\n",
                    run.name.c_str(), r.controller.c_str(), variant.c_str(), r.success, r.cost, r.final_theta_error,
                    r.theta_error_second_half, r.solve_ms_median, r.solve_ms_p95, r.solve_ms_max);
        std::fflush(stdout);
        table << run.name << "," << r.controller << "," << variant << "," << r.success << "," << r.cost << ","
              << r.final_theta_error << "," << r.theta_error_second_half << "," << r.solve_ms_median << ","
              << r.solve_ms_p95 << "," << r.solve_ms_max << "," << r.estimation_ms_median << ","
              << (r.solve_ms_p95 > 0.0 ? 1e3 / r.solve_ms_p95 : 0.0) << "," << r.estimator_failures << ","
              << r.estimation_ms_p95 << "," << r.estimator_iterations_median << "," << r.planning_ms_median << "\n";
        if (budget.iterations > 0 || budget.cold_mhe || budget.plan_from_window) continue;
        // (the open-loop runs are traced too, for the plots: controller "<name> open loop")
        const std::string traced = budget.open_loop ? r.controller + " open loop" : r.controller;
        for (const auto& s : r.trace) {
          trace << run.name << "," << traced << "," << s.step << "," << s.time << "," << join(s.x) << ","
                << join(s.u) << "," << join(s.theta_estimate) << "," << s.solve_ms << "," << s.estimation_ms << ","
                << s.status << "\n";
        }
      }
    }
  }
  return 0;
}
