#include "problems/task_options.h"

#include <string>

#include "ocp/types.h"

namespace ocp::tasks {

TaskGrid ResolveTimeGrid(const TaskOptions& options, int default_horizon, double final_time) {
  if (options.horizon < 0) {
    throw InvalidProblemError("horizon", "must be >= 1 (or 0 for the default), got " + std::to_string(options.horizon));
  }
  ValidateIntegrator(options.integrator);
  const int horizon = options.horizon == 0 ? default_horizon : options.horizon;
  return TaskGrid{horizon, final_time / horizon};
}

std::vector<Stage> RepeatStage(const Stage& stage, int horizon) {
  return std::vector<Stage>(static_cast<size_t>(horizon), stage);
}

}  // namespace ocp::tasks
