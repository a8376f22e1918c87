// <ocp/solvers/augmented_lagrangian.h>: the -al solvers: augmented-Lagrangian outer loop around PDDP.
// Users include <ocp/...> only; the declarations still live in <ddp/augmented_lagrangian.h>, which the
// ocpbench::solvers target puts on the include path, so that spelling keeps working while the
// tree moves.
#pragma once

#include <ddp/augmented_lagrangian.h>
