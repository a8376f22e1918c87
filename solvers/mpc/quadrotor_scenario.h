// The adaptive-MPC quadrotor scenario: fly from rest at the origin to hover at (1, 1, 1) m with an
// unknown payload — the plant's mass is 0.7 kg, the controller believes the nominal 0.468 kg
// (quadrotor.h, Luukkonen 2011); arm and inertias known to both (θ = mass only, np = 1).
//   Δt = 0.02 s, RK4; 150 steps (3 s); planning over N = 50 stages (1 s) with the quadrotor
//   task's costs; thrust 0 ≤ f_i ≤ 3 N; estimation window H = 25 steps, W_y = 100, W_w = 100,
//   mass prior weight 0.1.
// Success: over the last 0.5 s the position is within 5 cm of the goal. (A model whose mass is
// too small asks for too little thrust at hover: MPC without integral action settles low.)
#pragma once

#include "mpc/adaptive_mpc.h"

namespace ocp {

struct QuadrotorScenarioOptions {
  double measurement_noise = 0.0;
  unsigned seed = 1;
  int steps = 150;
};

AdaptiveMpcScenario MakeQuadrotorAdaptiveScenario(const QuadrotorScenarioOptions& options = {});

}  // namespace ocp
