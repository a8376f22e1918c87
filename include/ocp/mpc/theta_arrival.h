// <ocp/mpc/theta_arrival.h>: ThetaArrival: the arrival cost on θ.
// Users include <ocp/...> only; the declarations still live in <mpc/theta_arrival.h>, which the
// ocpbench::mpc target puts on the include path, so that spelling keeps working while the
// tree moves.
#pragma once

#include <mpc/theta_arrival.h>
