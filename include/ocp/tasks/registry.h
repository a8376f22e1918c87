// <ocp/tasks/registry.h>: the task registry (FindTask, the tasks of `ocpbench list`).
// Users include <ocp/...> only; the declarations still live in <problems/registry.h>, which the
// ocpbench::tasks target puts on the include path, so that spelling keeps working while the
// tree moves.
#pragma once

#include <problems/registry.h>
