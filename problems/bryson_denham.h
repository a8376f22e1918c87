// bryson_denham: the state-constrained double integrator of Bryson, Denham & Dreyfus (1963;
// Bryson & Ho, Applied Optimal Control, §3.11):
//   ẋ = v, v̇ = u,  (x, v)(0) = (0, 1),  (x, v)(1) = (0, -1),  x ≤ l,  J = ½∫_0^1 u² dt.
// With l = 1/9 ≤ 1/6 the optimum is J = 4/(9 l) = 4 (the state constraint is active on
// [3l, 1 - 3l]). Discretisation: T = 100 stages (chosen), RK4 — exact for a double integrator
// with piecewise-constant u — and ℓ = ½ u² Δt, the exact integral; the bound x ≤ l is imposed
// at the grid points and the terminal state by a terminal equality constraint. No parameters
// (np = 0). Initial guess (chosen): u = 0.
#pragma once

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct BrysonDenhamConstants {
  double bound = 1.0 / 9.0;  // l
  int default_horizon = 100;
  static double OptimalCost(double l = 1.0 / 9.0) { return 4.0 / (9.0 * l); }  // valid for l ≤ 1/6
};

Problem MakeBrysonDenham(const TaskOptions& options = {});

}  // namespace ocp::tasks
