// <ocp/solvers/bilevel_solver.h>: BilevelSolver: NLopt over θ around an inner DDP.
// Users include <ocp/...> only; the declarations still live in <nlopt/bilevel_solver.h>, which the
// ocpbench::solvers target puts on the include path, so that spelling keeps working while the
// tree moves.
#pragma once

#include <nlopt/bilevel_solver.h>
