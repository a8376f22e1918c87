// Initialisation strategies of the benchmark protocol. Each is applied identically to every
// solver of a run, so that a comparison stays fair, and the result row records it (variant).
//   task          the task's own guess: its controls and θ, states by their rollout (default).
//   continuation  grid continuation: solve the task on a coarse grid (the same final time, T/2^k
//                 stages, the coarsest with at least kMinContinuationHorizon), then each finer
//                 grid from the previous solution resampled (controls piecewise constant in time,
//                 states linearly, θ carried), up to T. The report is the last grid's, with the
//                 iterations, evaluations and times of every grid summed: the cost of the whole
//                 strategy, not of its last solve.
#pragma once

#include <string>
#include <vector>

#include "ocp/problem.h"
#include "ocp/solve_report.h"
#include "problems/task_options.h"
#include "solver_registry.h"

namespace ocp::bench {

enum class Initialization { kTask, kContinuation };

// "task" or "continuation"; throws PlanError naming the known ones.
Initialization ParseInitialization(const std::string& text);
std::string InitializationName(Initialization init);

constexpr int kMinContinuationHorizon = 50;
// The grids of a continuation to T, coarsest first, T last (just {T} if T/2 < the minimum).
std::vector<int> ContinuationHorizons(int horizon);

// The problem on a finer grid started from a solution on a coarser one (same final time).
Problem ResampledStart(const Problem& fine, const SolveReport& coarse);

// Solves `problem` (task `task` built with `options`) with the solver under the strategy.
SolveReport SolveWithInitialization(const std::string& task, const tasks::TaskOptions& options, const Problem& problem,
                                    const std::string& solver, const SolverSettings& settings, Initialization init);

}  // namespace ocp::bench
