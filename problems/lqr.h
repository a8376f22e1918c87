// lqr: a planar point mass (2-D double integrator) driven to the origin; linear dynamics and
// quadratic cost, so its optimum is the finite-horizon Riccati solution (the analytic reference
// for every solver). θ = (m), the mass, enters the map through B/m.
//
//   state x = (p_x, p_y, v_x, v_y) [m, m/s], control u = (f_x, f_y) [N]
//   x⁺ = A x + B u / m,  A = [I  Δt I; 0  I],  B = [½Δt² I; Δt I]   (exact zero-order hold)
//   ℓ = ½ Δt (xᵀ Q x + uᵀ R u),  Φ = ½ x_Tᵀ Q_f x_T
// Numbers (chosen, no physical source needed): m = 1 kg, Δt = 0.1 s, T = 50 (5 s),
// Q = diag(1, 1, 0.1, 0.1), R = diag(0.1, 0.1), Q_f = diag(100, 100, 10, 10),
// x_0 = (1, -1, 0, 0.5), no bounds, initial guess u = 0.
#pragma once

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct LqrDynamics {
  static constexpr int kNx = 4, kNu = 2, kNp = 1;
  double dt = 0.1;  // step of the exact discretisation [s]

  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* x_next) const {
    const T inv_mass = 1.0 / p[0];
    for (int i = 0; i < 2; ++i) {
      x_next[i] = x[i] + dt * x[i + 2] + (0.5 * dt * dt) * u[i] * inv_mass;
      x_next[i + 2] = x[i + 2] + dt * u[i] * inv_mass;
    }
  }
};

struct LqrConstants {
  double mass = 1.0;         // [kg]
  double final_time = 5.0;   // [s]
  int default_horizon = 50;  // Δt = 0.1 s
};

Problem MakeLqr(const TaskOptions& options = {});

}  // namespace ocp::tasks
