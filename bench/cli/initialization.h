// Initialisation strategies of the benchmark protocol. Each is applied identically to every
// solver of a run, so that a comparison stays fair, and the result row records it (variant).
//   task          the task's own guess: its controls and θ, states by their rollout (default).
//   continuation  horizon continuation: solve the task with T/2^k stages (the fewest with at
//                 least kMinContinuationHorizon), then with twice as many from that solution, up
//                 to T. Two kinds, by the task (TaskInfo::fixed_time_step):
//                 - refinement (a task whose final time is fixed, most of them): the same final
//                   time on a coarser grid, the solution resampled onto the finer one (controls
//                   piecewise constant in time, states linearly, θ carried);
//                 - extension (a task whose step is fixed, e.g. cartpole_long): a shorter final
//                   time, the solution kept on its stages and the new ones seeded with a
//                   stabilising LQ tail.
//                 (The two seeding steps are ResampledStart and ExtendedStart, <ocp/warm_start.h>.)
//                 The report is the last horizon's, with the iterations, evaluations and times of
//                 every level summed: the cost of the whole strategy, not of its last solve; its
//                 reason ends with the levels' path ("[continuation by extension T=50: ...]").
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

// Solves `problem` (task `task` built with `options`) with the solver under the strategy.
SolveReport SolveWithInitialization(const std::string& task, const tasks::TaskOptions& options, const Problem& problem,
                                    const std::string& solver, const SolverSettings& settings, Initialization init);

}  // namespace ocp::bench
