// catalyst_mixing: optimal mixing policy of two catalysts along a plug-flow reactor
// (COPS 3.0, Dolan, Moré & Munson 2004, §4; from von Stryk 1999):
//   ẋ1 = u (10 x2 − x1),  ẋ2 = u (x1 − 10 x2) − (1 − u) x2,  x(0) = (1, 0),  t ∈ [0, 1],
//   0 ≤ u ≤ 1,  min −1 + x1(1) + x2(1).
// COPS reports trapezoid-collocation optima −4.80694e-2 (100 intervals) and −4.80591e-2 (200);
// their error is O(h²), so Richardson extrapolation (4·J200 − J100)/3 = −4.805567e-2 estimates
// the continuous optimum to about 1e-7 (the rounding of the published digits). This task is
// RK4 with piecewise-constant u, not COPS' trapezoid (which puts u at the nodes), so the
// tests compare it with the extrapolated continuous value, not the per-grid values.
// The optimal control is bang–singular–bang (u = 1, then an interior singular arc, then 0).
// No parameters (np = 0); T = 100 (COPS' smaller grid). Initial guess (COPS): u = 0.
#pragma once

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct CatalystMixingConstants {
  int default_horizon = 100;
  double cops_trapezoid_100 = -4.80694e-2;
  double cops_trapezoid_200 = -4.80591e-2;
  // Richardson extrapolation of the two published values (trapezoid error is O(h²)).
  double ContinuousOptimum() const { return (4.0 * cops_trapezoid_200 - cops_trapezoid_100) / 3.0; }
};

Problem MakeCatalystMixing(const TaskOptions& options = {});

}  // namespace ocp::tasks
