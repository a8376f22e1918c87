#include "initialization.h"

#include <algorithm>
#include <cmath>

#include "benchmark_plan.h"
#include "ocp/warm_start.h"
#include "problems/registry.h"

namespace ocp::bench {

Initialization ParseInitialization(const std::string& text) {
  if (text == "task") return Initialization::kTask;
  if (text == "continuation") return Initialization::kContinuation;
  throw PlanError("unknown initialisation '" + text + "' (known: task, continuation)");
}

std::string InitializationName(Initialization init) {
  return init == Initialization::kTask ? "task" : "continuation";
}

std::vector<int> ContinuationHorizons(int horizon) {
  std::vector<int> grids{horizon};
  while (grids.back() / 2 >= kMinContinuationHorizon) grids.push_back(grids.back() / 2);
  std::reverse(grids.begin(), grids.end());
  return grids;
}

SolveReport SolveWithInitialization(const std::string& task, const tasks::TaskOptions& options, const Problem& problem,
                                    const std::string& solver, const SolverSettings& settings, Initialization init) {
  if (init == Initialization::kTask) return RunSolver(solver, problem, settings);
  const std::vector<int> grids = ContinuationHorizons(problem.horizon());
  const bool extend = tasks::FindTask(task).fixed_time_step;  // else refine
  SolveReport total, level;
  int iterations = 0, outer = 0, evaluations = 0, fallbacks = 0;
  double time_offset = 0.0;
  TimingBreakdown timing;
  std::vector<IterationRecord> history;
  std::string path;
  for (size_t g = 0; g < grids.size(); ++g) {
    const bool last = g + 1 == grids.size();
    Problem grid = last ? problem : tasks::FindTask(task).make({grids[g], options.integrator});
    // A previous grid's answer seeds this one if it is a finite iterate; else the task's guess.
    const bool seeded = g > 0 && level.usable() && level.controls.allFinite() && level.theta.allFinite() &&
                        (level.states.size() == 0 || level.states.allFinite());
    if (seeded) grid = extend ? ExtendedStart(grid, level) : ResampledStart(grid, level);
    level = RunSolver(solver, grid, settings);
    iterations += level.iterations;
    outer += level.outer_iterations;
    evaluations += level.function_evaluations;
    fallbacks += level.fallback_iterations;
    timing.derivatives_s += level.timing.derivatives_s;
    timing.backward_s += level.timing.backward_s;
    timing.forward_s += level.timing.forward_s;
    const int iteration_offset = history.empty() ? 0 : history.back().iteration;
    for (IterationRecord r : level.history) {
      r.iteration += iteration_offset;
      r.time_s += time_offset;
      history.push_back(r);
    }
    time_offset += level.timing.total_s;
    timing.total_s = time_offset;
    path += (path.empty() ? "" : ", ") + std::string("T=") + std::to_string(grids[g]) + ": " +
            SolveStatusName(level.status) + " in " + std::to_string(level.iterations) + (seeded || g == 0 ? "" : " (unseeded)");
  }
  total = level;
  total.iterations = iterations;
  total.outer_iterations = outer;
  total.function_evaluations = evaluations;
  total.fallback_iterations = fallbacks;
  total.timing = timing;
  total.history = std::move(history);
  total.reason = level.reason + " [continuation by " + (extend ? "extension " : "refinement ") + path + "]";
  return total;
}

}  // namespace ocp::bench
