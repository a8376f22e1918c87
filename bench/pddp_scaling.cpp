// Time per PDDP iteration on cartpole as the horizon grows (T = 50 ... 1600, fixed final time,
// so the step shrinks), with the growth exponent fitted by least squares on log(time) vs log(T).
// Each horizon: a warm-up solve, then the median of `repeats` solves of exactly `iterations`
// iterations. Writes results/pddp_scaling.csv (or the path given as the first argument).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "ddp/pddp_solver.h"
#include "problems/cartpole.h"

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "results/pddp_scaling.csv";
  const int iterations = 5, repeats = 5;
  FILE* csv = std::fopen(out.c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "pddp_scaling: cannot write %s\n", out.c_str());
    return 2;
  }
  std::fprintf(csv, "task,solver,horizon,iterations,ms_per_iteration_median,ms_per_iteration_min,ms_per_iteration_max\n");
  std::vector<double> log_T, log_ms;
  for (const char* variant : {"pddp", "pddp-gn"}) {
    log_T.clear();
    log_ms.clear();
    for (int T = 50; T <= 1600; T *= 2) {
      ocp::PddpOptions options;
      options.max_iterations = iterations;
      options.gradient_tolerance = 0.0;
      options.cost_tolerance = 0.0;
      if (std::string(variant) == "pddp-gn") options.second_order = ocp::PddpOptions::SecondOrder::kGaussNewton;
      ocp::PddpSolver solver(ocp::tasks::MakeCartpole({T}), options);
      solver.Solve();  // warm-up
      std::vector<double> ms;
      for (int r = 0; r < repeats; ++r) {
        const ocp::SolveReport report = solver.Solve();
        ms.push_back(1e3 * report.timing.total_s / std::max(1, report.iterations));
      }
      std::sort(ms.begin(), ms.end());
      const double median = ms[ms.size() / 2];
      std::fprintf(csv, "cartpole,%s,%d,%d,%.6f,%.6f,%.6f\n", variant, T, iterations, median, ms.front(), ms.back());
      std::printf("%-8s T=%5d  %9.3f ms/iteration (min %.3f, max %.3f)\n", variant, T, median, ms.front(), ms.back());
      log_T.push_back(std::log(T));
      log_ms.push_back(std::log(median));
    }
    double mx = 0, my = 0;
    for (size_t i = 0; i < log_T.size(); ++i) mx += log_T[i] / log_T.size(), my += log_ms[i] / log_T.size();
    double sxy = 0, sxx = 0;
    for (size_t i = 0; i < log_T.size(); ++i) sxy += (log_T[i] - mx) * (log_ms[i] - my), sxx += (log_T[i] - mx) * (log_T[i] - mx);
    std::printf("%-8s fitted growth exponent: time per iteration ~ T^%.3f\n", variant, sxy / sxx);
  }
  std::fclose(csv);
  return 0;
}
