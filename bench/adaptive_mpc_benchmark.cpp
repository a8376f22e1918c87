// Closed-loop adaptive MPC on the cartpole scenario (solvers/mpc/cartpole_scenario.h): the four
// controllers on three runs — noiseless, measurement noise σ = 0.01 (seed 1), and a payload drop
// half-way (noiseless) — written as
//   <dir>/adaptive_mpc.csv        run, controller, success, closed-loop cost, final relative θ error,
//                                 solve time per step (median, max) [ms], estimator failures
//   <dir>/adaptive_mpc_trace.csv  run, controller, step, time, x0..x3, u, theta0..theta2, solve_ms, status
// Plots: bench/plot_adaptive.py. Usage: adaptive_mpc_benchmark [dir, default results]
#include <cstdio>
#include <fstream>
#include <string>

#include "mpc/cartpole_scenario.h"

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "results";
  std::ofstream table(dir + "/adaptive_mpc.csv"), trace(dir + "/adaptive_mpc_trace.csv");
  if (!table || !trace) {
    std::fprintf(stderr, "adaptive_mpc_benchmark: cannot write into %s\n", dir.c_str());
    return 2;
  }
  table << "run,controller,success,cost,final_theta_error,solve_ms_median,solve_ms_max,estimator_failures\n";
  trace << "run,controller,step,time,x0,x1,x2,x3,u,theta0,theta1,theta2,solve_ms,status\n";
  struct Run {
    std::string name;
    ocp::CartpoleScenarioOptions options;
  };
  ocp::CartpoleScenarioOptions noisy, drop;
  noisy.measurement_noise = 0.01;
  drop.payload_drop = true;
  for (const Run& run : {Run{"noiseless", {}}, Run{"noise_0.01", noisy}, Run{"payload_drop", drop}}) {
    const ocp::AdaptiveMpcScenario scenario = ocp::MakeCartpoleAdaptiveScenario(run.options);
    for (auto controller : {ocp::AdaptiveController::kFixedWrong, ocp::AdaptiveController::kTwoStage,
                            ocp::AdaptiveController::kJoint, ocp::AdaptiveController::kOracle}) {
      const ocp::ClosedLoopResult r = ocp::RunClosedLoop(scenario, controller);
      std::printf("%-13s %-16s success %d  cost %9.3f  final theta error %.3g  solve ms median %.2f max %.1f\n",
                  run.name.c_str(), r.controller.c_str(), r.success, r.cost, r.final_theta_error, r.solve_ms_median,
                  r.solve_ms_max);
      table << run.name << "," << r.controller << "," << r.success << "," << r.cost << "," << r.final_theta_error << ","
            << r.solve_ms_median << "," << r.solve_ms_max << "," << r.estimator_failures << "\n";
      for (const auto& s : r.trace) {
        trace << run.name << "," << r.controller << "," << s.step << "," << s.time;
        for (int i = 0; i < 4; ++i) trace << "," << s.x[i];
        trace << "," << s.u[0];
        for (int i = 0; i < 3; ++i) trace << "," << s.theta_estimate[i];
        trace << "," << s.solve_ms << "," << s.status << "\n";
      }
    }
  }
  return 0;
}
