// <ocp/mpc/adaptive_mpc.h>: closed-loop adaptive MPC scenarios.
// Users include <ocp/...> only; the declarations still live in <mpc/adaptive_mpc.h>, which the
// ocpbench::mpc target puts on the include path, so that spelling keeps working while the
// tree moves.
#pragma once

#include <mpc/adaptive_mpc.h>
