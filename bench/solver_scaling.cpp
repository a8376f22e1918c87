// Time to solution of the cartpole swing-up (θ fixed) by DDP, iLQR, Ipopt and the SQP as the horizon
// grows (T = 50 ... 1600, fixed final time), all in one run from the same rollout start:
// iterations, wall time (median of `repeats` after a warm-up), ms per iteration, final cost, and
// the fitted growth exponent of ms/iteration. Writes results/solver_scaling.csv (or argv[1]).
#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "ddp/pddp_solver.h"
#include "ipopt/ipopt_solver.h"
#include "sqp/sqp_solver.h"
#include "problems/cartpole.h"

namespace {

double FittedExponent(const std::vector<double>& T, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (size_t i = 0; i < T.size(); ++i) mx += std::log(T[i]) / T.size(), my += std::log(y[i]) / T.size();
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < T.size(); ++i) {
    sxy += (std::log(T[i]) - mx) * (std::log(y[i]) - my);
    sxx += (std::log(T[i]) - mx) * (std::log(T[i]) - mx);
  }
  return sxy / sxx;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "results/solver_scaling.csv";
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  const int max_horizon = argc > 3 ? std::atoi(argv[3]) : 1600;
  FILE* csv = std::fopen(out.c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "solver_scaling: cannot write %s\n", out.c_str());
    return 2;
  }
  std::fprintf(csv, "task,solver,horizon,status,iterations,cost,wall_ms_median,wall_ms_min,wall_ms_max,ms_per_iteration\n");
  using Run = std::function<ocp::SolveReport(const ocp::Problem&)>;
  const std::vector<std::pair<std::string, Run>> solvers = {
      {"ddp", [](const ocp::Problem& p) {
         ocp::PddpOptions o;
         o.optimize_parameters = false;
         return ocp::PddpSolver(p, o).Solve();
       }},
      {"ilqr", [](const ocp::Problem& p) {
         ocp::PddpOptions o;
         o.optimize_parameters = false;
         o.second_order = ocp::PddpOptions::SecondOrder::kGaussNewton;
         return ocp::PddpSolver(p, o).Solve();
       }},
      {"ipopt", [](const ocp::Problem& p) {
         ocp::IpoptOptions o;
         o.optimize_parameters = false;
         return ocp::IpoptSolver(p, o).Solve();
       }},
      {"sqp", [](const ocp::Problem& p) {
         ocp::SqpOptions o;
         o.optimize_parameters = false;
         return ocp::SqpSolver(p, o).Solve();
       }},
  };
  for (const auto& [name, run] : solvers) {
    std::vector<double> horizons, per_iteration;
    for (int T = 50; T <= max_horizon; T *= 2) {
      const ocp::Problem problem = ocp::tasks::MakeCartpole({T});
      ocp::SolveReport report = run(problem);  // warm-up
      std::vector<double> ms;
      for (int r = 0; r < repeats; ++r) {
        report = run(problem);
        ms.push_back(1e3 * report.timing.total_s);
      }
      std::sort(ms.begin(), ms.end());
      const double median = ms[ms.size() / 2], per_it = median / std::max(1, report.iterations);
      std::fprintf(csv, "cartpole,%s,%d,%s,%d,%.10g,%.4f,%.4f,%.4f,%.5f\n", name.c_str(), T,
                   ocp::SolveStatusName(report.status).c_str(), report.iterations, report.cost, median, ms.front(),
                   ms.back(), per_it);
      std::fflush(csv);
      std::fprintf(stderr, "%-6s T=%5d %-16s %4d it  cost %.8f  %10.2f ms  (%.4f ms/it)\n", name.c_str(), T,
                   ocp::SolveStatusName(report.status).c_str(), report.iterations, report.cost, median, per_it);
      horizons.push_back(T);
      per_iteration.push_back(per_it);
    }
    std::printf("%-6s ms/iteration ~ T^%.3f\n", name.c_str(), FittedExponent(horizons, per_iteration));
  }
  std::fclose(csv);
  return 0;
}
