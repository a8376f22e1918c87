// <ocp/solvers/pddp_solver.h>: PddpSolver: DDP, iLQR, PDDP (single and multiple shooting).
// Users include <ocp/...> only; the declarations still live in <ddp/pddp_solver.h>, which the
// ocpbench::solvers target puts on the include path, so that spelling keeps working while the
// tree moves.
#pragma once

#include <ddp/pddp_solver.h>
