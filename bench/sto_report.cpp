// Switching-time tasks in physical time: for each STO task, PDDP-AL, Ipopt and the SQP from the
// same guess; writes
//   results/sto_trajectories.csv  task, solver, mode, stage, time [s], kind (x/u), index, value
//   results/sto_durations.csv     task, iteration, d_1..d_M of PDDP-AL's inner iterations
// (the durations over the iterations; Ipopt's and the SQP's are not exposed per iteration), and
// prints one summary line per solve. Plots: bench/plot_sto.py.
// Usage: sto_report [output directory, default results]
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "ddp/augmented_lagrangian.h"
#include "ocp/switching_time.h"
#include "problems/cartpole_sto.h"
#include "problems/lift_cruise.h"
#include "problems/quadrotor_sto.h"
#include "problems/switched_lq_sto.h"
#include "solver_registry.h"

int main(int argc, char** argv) {
  const std::string directory = argc > 1 ? argv[1] : "results";
  std::ofstream trajectories(directory + "/sto_trajectories.csv"), durations(directory + "/sto_durations.csv");
  if (!trajectories || !durations) {
    std::fprintf(stderr, "sto_report: cannot write into %s\n", directory.c_str());
    return 2;
  }
  trajectories << "task,solver,mode,stage,time,kind,index,value\n";
  durations << "task,iteration,mode,duration\n";
  // cartpole_sto twice: from its own guess and from the manoeuvre as state guess (two minima).
  const std::vector<ocp::SwitchingTimeDefinition> definitions = {
      ocp::tasks::MakeSwitchedLqStoDefinition(), ocp::tasks::MakeCartpoleStoDefinition(),
      ocp::tasks::MakeCartpoleStoStateGuessDefinition(),
      ocp::tasks::MakeQuadrotorStoDefinition(), ocp::tasks::MakeLiftCruiseDefinition(),
      ocp::tasks::MakeLiftCruiseLandingDefinition()};
  for (const auto& d : definitions) {
    const ocp::Problem p = ocp::MakeSwitchingTimeProblem(d);
    const std::vector<int> starts = ocp::ModeStartStages(d);
    const int M = static_cast<int>(d.modes.size());
    for (const std::string solver : {"pddp-al", "ipopt", "sqp"}) {
      ocp::SolveReport r;
      if (solver == "pddp-al") {
        ocp::AugmentedLagrangianOptions o;
        int counter = 0;
        o.inner.iteration_callback = [&](int, double, const ocp::Vector& theta) {
          ++counter;
          for (int i = 0; i < M; ++i) durations << d.name << "," << counter << "," << i << "," << theta[i] << "\n";
        };
        r = ocp::AugmentedLagrangianSolver(p, o).Solve();
      } else {
        r = ocp::RunSolver(solver, p);
      }
      std::printf("%-16s %-8s %-18s J = %.9g, d = (", d.name.c_str(), solver.c_str(),
                  ocp::SolveStatusName(r.status).c_str(), r.cost);
      for (int i = 0; i < M; ++i) std::printf("%s%.5g", i ? ", " : "", r.theta[i]);
      std::printf(") s, %d iterations, %.1f ms\n", r.iterations, 1e3 * r.timing.total_s);
      if (!r.usable() || r.states.cols() != p.horizon() + 1) continue;
      const ocp::Vector times = ocp::StageTimes(d, r.theta.head(M));
      for (int t = 0; t <= p.horizon(); ++t) {
        int mode = 0;
        while (mode + 1 < M && t >= starts[mode + 1]) ++mode;
        for (int i = 0; i < p.nx(); ++i)
          trajectories << d.name << "," << solver << "," << mode << "," << t << "," << times[t] << ",x," << i << ","
                       << r.states(i, t) << "\n";
        if (t < p.horizon())
          for (int i = 0; i < p.nu(); ++i)
            trajectories << d.name << "," << solver << "," << mode << "," << t << "," << times[t] << ",u," << i << ","
                         << r.controls(i, t) << "\n";
      }
    }
  }
  return 0;
}
