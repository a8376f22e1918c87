// steering: linear-tangent steering, minimum time (COPS 3.0, Dolan, Moré & Munson 2004, §5):
//   ẋ1 = x3, ẋ2 = x4, ẋ3 = a cos u, ẋ4 = a sin u,  a = 100,  |u| ≤ π/2,  x(0) = 0,
//   x2(t_f) = 5, x3(t_f) = 45, x4(t_f) = 0 (x1 free),  min t_f.
// Continuous optimum t_f = 0.5545708783 (COPS; trapezoid with 200 intervals: 0.554577).
// θ = (t_f): normalised time τ ∈ [0, 1], dynamics scaled by t_f, RK4, T = 100 (chosen);
// Φ = t_f, the final conditions as a terminal equality constraint. Initial guess (COPS):
// t_f = 1, u = 0.
#pragma once

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct SteeringConstants {
  double acceleration = 100.0;  // a
  int default_horizon = 100;
  double reference_final_time = 0.5545708783;  // COPS, continuous optimum
};

Problem MakeSteering(const TaskOptions& options = {});

}  // namespace ocp::tasks
