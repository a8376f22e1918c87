// path_constrained_lq: a linear-quadratic problem with a time-varying state path constraint,
// problem 2 ("continuous state constraint") of the MISER3 manual (Jennings, Fisher, Teo & Goh),
// also TOMLAB PROPT's example 27:
//   ẋ1 = x2,  ẋ2 = −x2 + u,  x(0) = (0, −1),  t ∈ [0, 1],
//   J = ∫_0^1 x1² + x2² + 0.005 u² dt,
//   x2(t) ≤ 8 (t − 0.5)² − 0.5   (active around t = 0.5).
// Published optimum: J = 0.1698243 (PROPT, 50 collocation points). Discretisation: the integral
// is integrated along the dynamics by the chosen integrator's own quadrature (running_cost.h;
// the value a third state ẋ3 = the integrand would give); u piecewise constant; the constraint g_t = x2_t − 8(t_k − 0.5)² + 0.5 ≤ 0 is a
// path inequality at every grid point t_k = k Δt, k = 0..T−1 (it holds with a margin at t = 1).
// T = 100 stages (chosen). No parameters (np = 0). Initial guess (chosen): u = 0, which is
// feasible (x2 = −e^{−t} stays below the boundary); the unconstrained optimum is not.
#pragma once

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct PathConstrainedLqConstants {
  double control_weight = 0.005;
  double boundary_curvature = 8.0;  // the boundary 8 (t − 0.5)² − 0.5
  double boundary_offset = 0.5;
  int default_horizon = 100;
  static constexpr double kPublishedOptimum = 0.1698243;  // PROPT example 27 / MISER3 problem 2
};

Problem MakePathConstrainedLq(const TaskOptions& options = {});

}  // namespace ocp::tasks
