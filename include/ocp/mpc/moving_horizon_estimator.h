// <ocp/mpc/moving_horizon_estimator.h>: MovingHorizonEstimator.
// Users include <ocp/...> only; the declarations still live in <mpc/moving_horizon_estimator.h>, which the
// ocpbench::mpc target puts on the include path, so that spelling keeps working while the
// tree moves.
#pragma once

#include <mpc/moving_horizon_estimator.h>
