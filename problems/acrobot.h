// acrobot: swing-up of a two-link planar arm actuated at the elbow only (Spong 1995;
// Tedrake, Underactuated Robotics, ch. 3, whose equations are used here).
//
//   state x = (q1, q2, q̇1, q̇2), q1 shoulder angle from hanging down, q2 elbow angle relative
//   to link 1; control u = elbow torque [N m]
//   M(q) q̈ + C(q, q̇) q̇ = τ_g(q) + B u - b q̇,   B = (0, 1)
//   M11 = I1 + I2 + m2 l1² + 2 m2 l1 lc2 cos q2,  M12 = I2 + m2 l1 lc2 cos q2,  M22 = I2
//   C q̇ = (-2 m2 l1 lc2 sin q2 q̇1 q̇2 - m2 l1 lc2 sin q2 q̇2²,  m2 l1 lc2 sin q2 q̇1²)
//   τ_g = (-m1 g lc1 sin q1 - m2 g (l1 sin q1 + lc2 sin(q1+q2)),  -m2 g lc2 sin(q1+q2))
//   with uniform rods: lc_i = l_i / 2, I_i = m_i l_i² / 3 (inertia about the joint).
//   θ = (m1, m2, l1, l2) [kg, kg, m, m]
// Numbers: m1 = m2 = 1 kg, l1 = 1 m, l2 = 2 m, b = 0.1 N m s at both joints, g = 9.81: the
// acrobot of Drake's examples/acrobot (Tedrake), whose lc = (0.5, 1.0) and
// Ic = (0.083, 0.33) are the uniform-rod values above. |u| ≤ 20 N m, t_f = 5 s, T = 100
// (Δt = 0.05 s), RK4 (chosen). Start x_0 = 0 (hanging, at rest); target (π, 0, 0, 0).
// Cost (chosen): ℓ = ½Δt[(q1-π)² + q2² + 0.1(q̇1² + q̇2²) + 0.01 u²], Φ = ½[100((q1-π)² + q2²) + 10(q̇1² + q̇2²)].
#pragma once

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct AcrobotDynamics {
  static constexpr int kNx = 4, kNu = 1, kNp = 4;
  double gravity = 9.81;  // [m/s²]
  double damping = 0.1;   // b at both joints [N m s/rad], Drake's b1 = b2

  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    using std::cos;
    using std::sin;
    const T &m1 = p[0], &m2 = p[1], &l1 = p[2], &l2 = p[3];
    const T lc1 = 0.5 * l1, lc2 = 0.5 * l2;
    const T I1 = m1 * l1 * l1 / 3.0, I2 = m2 * l2 * l2 / 3.0;
    const T s1 = sin(x[0]), s2 = sin(x[1]), c2 = cos(x[1]), s12 = sin(x[0] + x[1]);
    const T coupling = m2 * l1 * lc2;  // m2 l1 lc2
    const T M11 = I1 + I2 + m2 * l1 * l1 + 2.0 * coupling * c2;
    const T M12 = I2 + coupling * c2;
    const T M22 = I2;
    // Right-hand side τ_g + B u - b q̇ - C q̇.
    const T r1 = -m1 * gravity * lc1 * s1 - m2 * gravity * (l1 * s1 + lc2 * s12) - damping * x[2] +
                 coupling * s2 * (2.0 * x[2] * x[3] + x[3] * x[3]);
    const T r2 = -m2 * gravity * lc2 * s12 + u[0] - damping * x[3] - coupling * s2 * x[2] * x[2];
    const T det = M11 * M22 - M12 * M12;
    xdot[0] = x[2];
    xdot[1] = x[3];
    xdot[2] = (M22 * r1 - M12 * r2) / det;
    xdot[3] = (M11 * r2 - M12 * r1) / det;
  }
};

struct AcrobotConstants {
  double m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 2.0;  // nominal θ
  double torque_limit = 20.0;                     // [N m]
  double final_time = 5.0;                        // [s]
  int default_horizon = 100;
};

Problem MakeAcrobot(const TaskOptions& options = {});

}  // namespace ocp::tasks
