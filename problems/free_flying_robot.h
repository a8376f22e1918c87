// free_flying_robot: Sakawa's free-flying robot in Betts' form (Practical Methods for Optimal
// Control, 2nd ed. §6, 3rd ed. example 10.43; as opty's and DT-QP's examples state it): a planar
// robot with two pairs of opposed thrusters, minimum fuel, fixed final time,
//   ẋ = v_x, ẏ = v_y, θ̇ = ω,  v̇_x = (F1 + F2) cos θ,  v̇_y = (F1 + F2) sin θ,  ω̇ = α F1 − β F2,
//   F1 = u1 − u2, F2 = u3 − u4, α = β = 0.2,  J = ∫_0^12 (u1 + u2 + u3 + u4) dt,
//   0 ≤ u_i ≤ 1, u1 + u2 ≤ 1, u3 + u4 ≤ 1 (path inequalities),
//   x(0) = (−10, −10, π/2, 0, 0, 0), x(12) = 0 (a terminal equality constraint).
// Published optimum J = 7.910154 (Betts, 2nd ed.; 7.9105565 in the 3rd). An L1 cost, linear in
// u, and dynamics linear in u: bang-bang thrust, and Q_uu carries no curvature of the cost's.
//
// The published trajectory is a local minimum of this statement. From u = 0 DDP-AL, the SQP and
// Ipopt find it at T = 100 (7.91598 / 7.91368, two switching patterns; 7.91069 at T = 400). A
// cheaper branch, J → 7.689 (7.7797 at T = 25, 7.6906 at T = 200, 7.6889 at T = 400; found by
// DDP-AL, iLQR-AL and Ipopt at different grids; its controls, re-simulated with 50-fold finer
// RK4, end at rest at the origin, tests/reference_problems_test.cpp), reaches |v_x| = 2.44.
// GPOPS-II's version of the problem bounds the speeds by 2, which excludes it; with that box the
// landscape measured here has several local minima per grid and Ipopt fails from u = 0 at
// T = 25…400, so the task keeps Betts' unbounded statement.
// Discretisation: T = 100 stages (chosen), RK4, ℓ = Δt Σ u_i (exact for piecewise-constant u).
// No parameters. Initial guess (chosen): u = 0.
#pragma once

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct FreeFlyingRobotConstants {
  double alpha = 0.2, beta = 0.2;
  double final_time = 12.0;
  int default_horizon = 100;
  double published_cost = 7.910154;  // Betts
  double gpops_speed_bound = 2.0;    // GPOPS-II's |v_x|, |v_y| ≤ 2 (not imposed here)
};

Problem MakeFreeFlyingRobot(const TaskOptions& options = {});

}  // namespace ocp::tasks
