// The list of built-in tasks, by name, for the CLI, the benchmarks and the test suite.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

// A published or analytic value of the continuous problem's optimal cost (the limit Δt → 0, not
// the value at any one horizon), for convergence studies.
struct TaskReference {
  double cost = std::numeric_limits<double>::quiet_NaN();  // NaN: none known
  std::string source;                                      // where it comes from, one line
  bool known() const { return cost == cost; }
};

struct TaskInfo {
  std::string name;         // what `ocpbench run --task` takes
  std::string description;  // one line
  std::function<Problem(const TaskOptions&)> make;  // builds the problem
  TaskReference reference = {};  // the continuous optimum's cost, if published
  // False: the final time is the task's and the horizon sets the step (most tasks). True: the
  // step is the task's and the horizon sets the final time; horizon continuation then extends
  // the horizon rather than refining the grid (bench/cli/initialization.h).
  bool fixed_time_step = false;
};

// All built-in tasks, in a fixed order.
const std::vector<TaskInfo>& AllTasks();
// The task called `name`; throws std::invalid_argument listing the known names otherwise.
const TaskInfo& FindTask(const std::string& name);

}  // namespace ocp::tasks
