// <ocp/solvers/sqp_solver.h>: SqpSolver: the sparse SQP on the transcription form.
// Users include <ocp/...> only; the declarations still live in <sqp/sqp_solver.h>, which the
// ocpbench::solvers target puts on the include path, so that spelling keeps working while the
// tree moves.
#pragma once

#include <sqp/sqp_solver.h>
