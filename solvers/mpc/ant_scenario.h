// The adaptive-MPC ant scenario (the PDDP talk's "Ant"): the MuJoCo quadruped of problems/ant.h
// moves its torso to x = 0.5 m while carrying a payload its controllers do not know about — the
// plant's torso weighs 5 kg, the controllers believe the model's 2 kg (θ = torso mass, np = 1).
//   Δt = 0.05 s (5 MuJoCo steps); 40 steps (2 s); planning over N = 15 stages (0.75 s) in the
//   tangent-space state (nx = 28), 3 warm-started Gauss-Newton iterations per step on 2 derivative
//   threads (real-time iterations: the rest of a plan's convergence is carried to the next step),
//   with the ant task's costs but the torso height weighted 100 in ℓ and Φ (with the task's 10
//   and 0 every controller, the oracle too, lets the 5 kg torso down onto the ground); motors
//   |u| ≤ 1; estimation window H = 10 steps, W_y = 100, W_w = 100 (MHE), mass prior weight 1;
//   the joint PDDP plans from the measured state (AdaptiveMpcScenario::joint_plan_from_measurement).
//   Every Jacobian is the model's (MuJoCo's transition differences, problems/ant.h).
// Success: the torso ends within 5 cm of the goal (x, y) and at height (z within 5 cm of the
// standing height: a torso the legs do not carry sags).
// Only available when MuJoCo is (tasks::HaveMujoco()); else MakeAntAdaptiveScenario throws
// std::runtime_error.
#pragma once

#include "mpc/adaptive_mpc.h"

namespace ocp {

struct AntScenarioOptions {
  double measurement_noise = 0.0;
  unsigned seed = 1;
  int steps = 40;
  double true_torso_mass = 5.0;  // [kg]: 2 kg torso + 3 kg payload
  int planner_iterations = 3;    // DDP/PDDP iterations per control step
  int threads = 2;               // derivative threads of the planners (PddpOptions::threads)
};

AdaptiveMpcScenario MakeAntAdaptiveScenario(const AntScenarioOptions& options = {});

}  // namespace ocp
