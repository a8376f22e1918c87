// Writes the closed-loop data behind the estimation task cartpole_mpc_window: one run of the
// adaptive-MPC cartpole scenario (solvers/mpc/cartpole_scenario.h) with measurement noise
// σ = 0.01 (seed 1) under the two-stage controller (Ceres MHE + DDP), 220 steps of 0.05 s — the
// swing-up, then balancing. Per step: the applied control u_k, the measurement y_k and the
// plant's true state x_k (the last row has no control). Doubles are written to 17 digits, so the
// file reproduces the run bit for bit. Usage: closed_loop_data [path, default
// data/cartpole_closed_loop.csv]. The committed file was written by this program; rerun it after
// changing the scenario, the controller or the solvers (the run depends on all three).
#include <cstdio>
#include <string>

#include "mpc/cartpole_scenario.h"

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "data/cartpole_closed_loop.csv";
  ocp::CartpoleScenarioOptions options;
  options.measurement_noise = 0.01;
  options.seed = 1;
  options.steps = 220;
  const ocp::AdaptiveMpcScenario scenario = ocp::MakeCartpoleAdaptiveScenario(options);
  const ocp::ClosedLoopResult run = ocp::RunClosedLoop(scenario, ocp::AdaptiveController::kTwoStage);
  FILE* out = std::fopen(path.c_str(), "w");
  if (!out) {
    std::fprintf(stderr, "closed_loop_data: cannot write %s\n", path.c_str());
    return 2;
  }
  std::fprintf(out,
               "# A closed-loop run of the adaptive-MPC cartpole scenario (solvers/mpc/cartpole_scenario.h):\n"
               "# plant theta = (m_c, m_p, l) = (%g, %g, %g), RK4, dt = %g s, no process noise;\n"
               "# every state measured with Gaussian noise sigma = %g (seed %u); controller %s;\n"
               "# %d steps, success %d. Written by bench/closed_loop_data.cpp; columns: step k, the control\n"
               "# u_k applied after measuring y_k (empty on the last row), y_k, the true state x_k.\n",
               scenario.theta_true[0], scenario.theta_true[1], scenario.theta_true[2], scenario.time_step,
               scenario.measurement_noise, scenario.seed, run.controller.c_str(), scenario.steps, run.success);
  std::fprintf(out, "step,u,y0,y1,y2,y3,x0,x1,x2,x3\n");
  for (const ocp::ClosedLoopStep& s : run.trace) {
    std::fprintf(out, "%d,", s.step);
    if (s.step < scenario.steps) std::fprintf(out, "%.17g", s.u[0]);
    for (int i = 0; i < 4; ++i) std::fprintf(out, ",%.17g", s.y[i]);
    for (int i = 0; i < 4; ++i) std::fprintf(out, ",%.17g", s.x[i]);
    std::fprintf(out, "\n");
  }
  std::fclose(out);
  std::printf("closed_loop_data: %s, %d steps, success %d, final theta error %.3g\n", path.c_str(), scenario.steps,
              run.success, run.final_theta_error);
  return 0;
}
