// <ocp/solvers/ceres_estimator.h>: CeresEstimator: estimation windows as least squares.
// Users include <ocp/...> only; the declarations still live in <ceres/ceres_estimator.h>, which the
// ocpbench::solvers target puts on the include path, so that spelling keeps working while the
// tree moves.
#pragma once

#include <ceres/ceres_estimator.h>
