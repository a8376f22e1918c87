// free_flying_robot: Sakawa's free-flying robot in Betts' form (Practical Methods for Optimal
// Control, 2nd ed., §6; also GPOPS-II's and PSOPT's examples): a planar robot with two pairs of
// opposed thrusters, minimum fuel, fixed final time,
//   ẋ = v_x, ẏ = v_y, θ̇ = ω,  v̇_x = (F1 + F2) cos θ,  v̇_y = (F1 + F2) sin θ,  ω̇ = α F1 − β F2,
//   F1 = u1 − u2, F2 = u3 − u4, α = β = 0.2,  J = ∫_0^12 (u1 + u2 + u3 + u4) dt,
//   0 ≤ u_i ≤ 1, u1 + u2 ≤ 1, u3 + u4 ≤ 1 (path inequalities),
//   x(0) = (−10, −10, π/2, 0, 0, 0), x(12) = 0 (a terminal equality constraint).
// Published optimum J = 7.910154 (Betts). An L1 cost, linear in u, and dynamics linear in u:
// bang-bang thrust, and Q_uu carries no curvature of the cost's. Discretisation: T = 100
// stages (chosen), RK4, ℓ = Δt Σ u_i (exact for piecewise-constant u). No parameters.
// Initial guess (chosen): u = 0.
#pragma once

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct FreeFlyingRobotConstants {
  double alpha = 0.2, beta = 0.2;
  double final_time = 12.0;
  int default_horizon = 100;
  double published_cost = 7.910154;  // Betts
};

Problem MakeFreeFlyingRobot(const TaskOptions& options = {});

}  // namespace ocp::tasks
