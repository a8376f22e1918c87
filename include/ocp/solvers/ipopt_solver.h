// <ocp/solvers/ipopt_solver.h>: IpoptSolver on the transcription form.
// Users include <ocp/...> only; the declarations still live in <ipopt/ipopt_solver.h>, which the
// ocpbench::solvers target puts on the include path, so that spelling keeps working while the
// tree moves.
#pragma once

#include <ipopt/ipopt_solver.h>
