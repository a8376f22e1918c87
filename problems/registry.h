// The list of built-in tasks, by name, for the CLI, the benchmarks and the test suite.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct TaskInfo {
  std::string name;         // what `ocpbench run --task` takes
  std::string description;  // one line
  std::function<Problem(const TaskOptions&)> make;  // builds the problem
};

// All built-in tasks, in a fixed order.
const std::vector<TaskInfo>& AllTasks();
// The task called `name`; throws std::invalid_argument listing the known names otherwise.
const TaskInfo& FindTask(const std::string& name);

}  // namespace ocp::tasks
