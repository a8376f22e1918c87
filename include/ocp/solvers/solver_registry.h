// <ocp/solvers/solver_registry.h>: RunSolver / FindSolver: every solver by its CLI name.
// Users include <ocp/...> only; the declarations still live in <solver_registry.h>, which the
// ocpbench::solvers target puts on the include path, so that spelling keeps working while the
// tree moves.
#pragma once

#include <solver_registry.h>
