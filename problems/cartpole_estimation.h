// cartpole_estimation: parameter estimation as an optimal-control problem. Noiseless states of
// the cartpole (cartpole.h dynamics) are recorded from x_0 = (0, 0.4, 0, 0) under a known
// two-tone force u_t = 4 sin(0.2 t) + 2 cos(0.53 t) with θ_true = (m_c, m_p, l) = (1, 0.1, 0.5),
// the task's nominal values. The problem tracks them:
//   ℓ_t = ½ Σ q_i (x_i − x̂_i,t)² + ½ r (u − û_t)²,  q = (100, 100, 10, 10), r = 10;  Φ likewise on x̂_T,
// with U and θ free, so (U, θ) = (û, θ_true) is the exact optimum, cost 0: every solver must
// recover θ_true from the guess θ_0 = (1.3, 0.15, 0.4). Bounds θ ∈ [0.1, 10] × [0.01, 5] × [0.05, 2].
// T = 100 samples over a 2 s window (Δt = 0.02 s); like every task, the horizon option keeps
// the window and changes Δt.
#pragma once

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct CartpoleEstimationConstants {
  int default_horizon = 100;
  double window = 2.0;  // [s], the length of the record
};

Problem MakeCartpoleEstimation(const TaskOptions& options = {});
// The same problem for any true θ (data), guess, number of samples and interval.
Problem MakeCartpoleEstimation(const Vector& theta_true, const Vector& theta_guess, int samples, double time_step,
                               Integrator integrator = Integrator::kRK4);

}  // namespace ocp::tasks
