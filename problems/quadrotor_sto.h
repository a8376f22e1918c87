// quadrotor_sto: quadrotor take-off → transit → hover as three modes whose durations
// θ = (d1, d2, d3) are optimised with d1 + d2 + d3 = 3 s fixed (terminal equality constraint);
// the quadrotor.h dynamics with its nominal constants (Luukkonen 2011), 0 ≤ f_i ≤ 3 N.
//   take-off: L = w + ½ 0.1 Σ(f_i − f̄)² + ½ 0.1 |ω|²; end cost ½ 50 (x² + y² + (z − 1)²) + ½ 5 |v|²
//             (at 1 m above the start, slow);
//   transit:  the same running cost; end cost ½ 50 |p − p_g|² + ½ 5 |v|², p_g = (1, 1, 1) m;
//   hover:    L = ½[Σ q (x − x̄)² + 0.1 Σ(f_i − f̄)²] (the quadrotor task's running cost, x̄ = hover
//             at p_g), end cost = the task's terminal cost.
// w = 1 per second of take-off and transit makes their durations a trade-off against thrust
// effort (weights chosen for that). f̄ = m g / 4. T = 90 (30 stages per mode), RK4; start at
// rest at the origin; initial guess d = (1, 1, 1), hover thrust.
#pragma once

#include "ocp/switching_time.h"
#include "problems/task_options.h"

namespace ocp::tasks {

SwitchingTimeDefinition MakeQuadrotorStoDefinition(const TaskOptions& options = {});
Problem MakeQuadrotorSto(const TaskOptions& options = {});

}  // namespace ocp::tasks
