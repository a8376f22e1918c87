// min_time_double_integrator: the classical time-optimal control problem (Pontryagin et al.
// 1962; Bryson & Ho §3.9, Kirk §5.4):
//   ṗ = v, v̇ = u, |u| ≤ 1, (p, v)(0) = (p0, 0), (p, v)(t_f) = (0, 0), min t_f.
// The optimum is bang–bang with one switch at t_f/2: t_f* = 2√|p0|.
// θ = (t_f): normalised time τ ∈ [0, 1], dynamics scaled by t_f, RK4 (exact for a double
// integrator with piecewise-constant u); Φ = t_f; the final state as a terminal equality
// constraint. For even T the switch falls on a grid point, so the discrete optimum is the
// continuous one (a discrete control is a continuous control, and the continuous optimum is
// representable). p0 = 2 (chosen): t_f* = 2√2. T = 40 (chosen). Initial guess (chosen):
// t_f = 4, u = 0.
#pragma once

#include <cmath>

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct MinTimeDoubleIntegratorConstants {
  double initial_position = 2.0;     // p0
  double initial_final_time = 4.0;   // guess for θ
  int default_horizon = 40;
  double OptimalFinalTime() const { return 2.0 * std::sqrt(std::abs(initial_position)); }
};

Problem MakeMinTimeDoubleIntegrator(const TaskOptions& options = {});

}  // namespace ocp::tasks
