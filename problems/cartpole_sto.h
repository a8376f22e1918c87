// cartpole_sto: cart-pole swing-up then balance as two modes whose durations θ = (d1, d2) are
// optimised with d1 + d2 = 4 s fixed (terminal equality constraint); the cartpole.h dynamics with
// its nominal constants (m_c = 1, m_p = 0.1, l = 0.5), |u| ≤ 10 N in both modes.
//   swing-up: L1 = w + ½ 0.01 u²  (w = 1 per second: the time to reach upright is what it
//             costs), end cost e1 = ½[50(a² + ϑ²) + 5(ȧ² + ϑ̇²)] at the switch: near upright;
//   balance:  L2 = ½[a² + ϑ² + 0.1(ȧ² + ϑ̇²) + 0.01 u²] (the cartpole task's running cost),
//             end cost = the terminal cost ½[100(a² + ϑ²) + 10(ȧ² + ϑ̇²)].
// A shorter swing-up saves w per second and needs more force: the switch time is a trade-off.
// (Weights chosen for that trade-off.) T = 80 (40 stages per mode), RK4; x_0 = (0, π, 0, 0);
// initial guess d = (2, 2), u = 0.
// The problem is multimodal (measured, T = 80): from this guess PDDP-AL, Ipopt and the SQP reach
// the same local minimum, J = 12.5193 at d1 = 1.5603 s, in which the pole falls again during the
// balance mode and is swung up a second time. cartpole_sto_state_guess is the same problem with
// the manoeuvre as the state guess (below); from it Ipopt, the SQP and
// PDDP-MS-AL reach J = 2.2540 at d1 = 1.7131 s (swing up once, then hold), while single-shooting
// PDDP-AL, which takes no state guess, stays at 12.5193.
#pragma once

#include "ocp/switching_time.h"
#include "problems/task_options.h"

namespace ocp::tasks {

SwitchingTimeDefinition MakeCartpoleStoDefinition(const TaskOptions& options = {});
Problem MakeCartpoleSto(const TaskOptions& options = {});
// cartpole_sto named cartpole_sto_state_guess, with the manoeuvre as state guess: the pole angle
// from π (hanging) to 0 (upright) linearly over the swing-up mode's stages, upright after it; the
// cart and the rates at 0.
SwitchingTimeDefinition MakeCartpoleStoStateGuessDefinition(const TaskOptions& options = {});
Problem MakeCartpoleStoStateGuess(const TaskOptions& options = {});

}  // namespace ocp::tasks
