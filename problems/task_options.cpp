#include "problems/task_options.h"

#include <string>

#include "ocp/types.h"

namespace ocp::tasks {

namespace {

int ResolveHorizon(const TaskOptions& options, int default_horizon) {
  if (options.horizon < 0) {
    throw InvalidProblemError("horizon", "must be >= 1 (or 0 for the default), got " + std::to_string(options.horizon));
  }
  ValidateIntegrator(options.integrator);
  return options.horizon == 0 ? default_horizon : options.horizon;
}

}  // namespace

TaskGrid ResolveTimeGrid(const TaskOptions& options, int default_horizon, double final_time) {
  const int horizon = ResolveHorizon(options, default_horizon);
  return TaskGrid{horizon, final_time / horizon};
}

TaskGrid ResolveFixedStepGrid(const TaskOptions& options, int default_horizon, double time_step) {
  return TaskGrid{ResolveHorizon(options, default_horizon), time_step};
}

std::vector<Stage> RepeatStage(const Stage& stage, int horizon) {
  return std::vector<Stage>(static_cast<size_t>(horizon), stage);
}

}  // namespace ocp::tasks
