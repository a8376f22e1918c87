// pendulum: torque-limited swing-up of a damped simple pendulum (point mass on a massless rod).
//
//   state x = (φ, ω) [rad, rad/s], φ = 0 hanging down, φ = π upright; control u = torque [N m]
//   φ̇ = ω,   ω̇ = (u - b ω) / (m l²) - (g / l) sin φ
//   θ = (m, l, b): mass [kg], length [m], viscous damping [N m s/rad]
// Numbers: m = 1, l = 1, b = 0.1 as in Tedrake, Underactuated Robotics, ch. 2 (simple
// pendulum); g = 9.81. |u| ≤ 5 N m, about half of m g l = 9.81, so the swing-up needs a
// pump (chosen for that reason). t_f = 5 s, T = 100 (Δt = 0.05 s), RK4.
// Cost (chosen): ℓ = ½Δt[(φ-π)² + 0.1 ω² + 0.1 u²], Φ = ½[100 (φ-π)² + 10 ω²].
// Start x_0 = (0, 0) at rest hanging down; initial guess u = 0.
#pragma once

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct PendulumDynamics {
  static constexpr int kNx = 2, kNu = 1, kNp = 3;
  double gravity = 9.81;  // [m/s²]

  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    using std::sin;
    const T& m = p[0];
    const T& l = p[1];
    const T& b = p[2];
    xdot[0] = x[1];
    xdot[1] = (u[0] - b * x[1]) / (m * l * l) - (gravity / l) * sin(x[0]);
  }
};

struct PendulumConstants {
  double mass = 1.0, length = 1.0, damping = 0.1;  // nominal θ
  double torque_limit = 5.0;                       // [N m]
  double final_time = 5.0;                         // [s]
  int default_horizon = 100;
};

Problem MakePendulum(const TaskOptions& options = {});

}  // namespace ocp::tasks
