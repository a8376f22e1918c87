// Options every task accepts, and the helper that resolves them against a task's defaults.
#pragma once

#include <vector>

#include "ocp/integrator.h"
#include "ocp/problem.h"

namespace ocp::tasks {

// What a user may change about a task without editing its header.
struct TaskOptions {
  int horizon = 0;                         // number of stages T; 0 = the task's default
  Integrator integrator = Integrator::kRK4;  // discretisation of continuous models
};

// Horizon and step after applying options: the final time stays the task's, so a longer
// horizon means a finer step (what a "scaling with T" sweep should vary).
// (A task's uniform grid; ocp::TimeGrid in time_grid.h is the general, non-uniform one.)
struct TaskGrid {
  int horizon;       // T
  double time_step;  // Δt = final_time / T
};
// Throws InvalidProblemError("horizon", ...) for a negative horizon.
TaskGrid ResolveTimeGrid(const TaskOptions& options, int default_horizon, double final_time);
// The other kind of task: a fixed step, so a longer horizon means a later final time T·Δt.
TaskGrid ResolveFixedStepGrid(const TaskOptions& options, int default_horizon, double time_step);

// T copies of one stage (the same shared models): the common time-invariant case.
std::vector<Stage> RepeatStage(const Stage& stage, int horizon);

}  // namespace ocp::tasks
