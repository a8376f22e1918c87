// <ocp/solvers/reduced_space_solver.h>: ReducedSpaceSolver: NLopt on J(U, θ) by rollout.
// Users include <ocp/...> only; the declarations still live in <nlopt/reduced_space_solver.h>, which the
// ocpbench::solvers target puts on the include path, so that spelling keeps working while the
// tree moves.
#pragma once

#include <nlopt/reduced_space_solver.h>
