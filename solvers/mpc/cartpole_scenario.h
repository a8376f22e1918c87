// The adaptive-MPC cartpole scenario: swing-up and balance of a cart-pole whose pole is heavier
// and longer than the controller believes (an unknown payload on the pole).
//   plant θ_true = (m_c, m_p, l) = (1.0, 0.4, 0.8) (cartpole.h units); belief (1.0, 0.1, 0.5),
//   the cartpole task's nominal values; |u| ≤ 10 N; Δt = 0.05 s, RK4; 120 steps (6 s);
//   planning over N = 40 stages (2 s) with the cartpole task's costs (ℓ = ½Δt[a² + ϑ² +
//   0.1(ȧ² + ϑ̇²) + 0.01u²], Φ = ½[100(a² + ϑ²) + 10(ȧ² + ϑ̇²)]); estimation window H = 20 steps,
//   W_y = 100 (all states measured), W_w = 100, θ prior weight 0.1; noise as given.
// Success: over the last second, |ϑ| < 0.2 rad (angle wrapped to (−π, π]) and |a| < 0.5 m
// (with wind, |a| < 0.1 m: a controller that does not know the force balances off the origin).
// (Numbers chosen so that a fixed wrong model fails; see the adaptive-MPC benchmark.)
#pragma once

#include "mpc/adaptive_mpc.h"

namespace ocp {

struct CartpoleScenarioOptions {
  double measurement_noise = 0.0, process_noise = 0.0;
  unsigned seed = 1;
  int steps = 120;
  bool payload_drop = false;  // the pole's extra mass falls off half-way (m_p back to 0.1)
  // A constant horizontal force on the cart [N] (wind) that the controllers' model does not know
  // at first: with it nonzero, θ gains a fourth component, the force f (the cart sees u + f;
  // believed 0, bounds ±5 N), estimated like the others. 0: the three-parameter scenario.
  double wind_force = 0.0;
};

AdaptiveMpcScenario MakeCartpoleAdaptiveScenario(const CartpoleScenarioOptions& options = {});

}  // namespace ocp
