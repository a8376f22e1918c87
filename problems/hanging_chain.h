// hanging_chain: the chain of minimal potential energy (COPS 3.0, Dolan, Moré & Munson 2004, §4),
// a uniform chain of length L hung between (0, a) and (1, b):
//   min ∫_0^1 x √(1 + u²) dt,  ẋ = u,  x(0) = a, x(1) = b,  ∫_0^1 √(1 + u²) dt = L,
//   a = 1, b = 3, L = 4 (COPS). The optimum is a catenary x = d + c cosh((t − t0)/c), whose
//   energy is 5.068480111 (c = 0.16369753, t0 = 0.41007994: solved from the end conditions and
//   the length, the energy integrated in closed form); COPS' trapezoid value on 199 intervals is
//   5.06891.
// x = (x, s, E): the height, the arc length s = ∫ √(1 + u²) and the energy E = ∫ x √(1 + u²) as
// states (as COPS' x3 and x2), u = the slope; RK4, T = 100 (chosen), Φ = E(1), the end height
// and the length a terminal equality (x, s)(1) = (b, L). No parameters. Initial guess: COPS'
// slope u(t) = 4 |b − a| (t − 1/4) (a parabola from a to b).
#pragma once

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct HangingChainConstants {
  double a = 1.0, b = 3.0, length = 4.0;
  int default_horizon = 100;
  double catenary_energy = 5.068480111;  // the continuous optimum (see above)
  double cops_energy_199 = 5.06891;      // COPS 3.0, trapezoid, 199 intervals
};

Problem MakeHangingChain(const TaskOptions& options = {});

}  // namespace ocp::tasks
