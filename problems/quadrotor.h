// quadrotor: point-to-point flight of a rigid-body quadrotor in "+" configuration, with the
// model of Luukkonen, "Modelling and control of quadcopter" (Aalto University, 2011), written
// with rotor thrusts as controls.
//
//   state x = (p, η, v, ω): position p [m] and velocity v [m/s] in the world frame (z up),
//     Euler angles η = (φ, ϑ, ψ) (roll, pitch, yaw; R = Rz(ψ) Ry(ϑ) Rx(φ)), body rates ω [rad/s]
//   control u = (f1, f2, f3, f4), rotor thrusts [N]; rotors 1, 3 on the body x axis, 2, 4 on y
//   ṗ = v,   v̇ = -g e3 + R e3 (Σ f_i) / m
//   η̇ = W(η)⁻¹ ω,  W⁻¹ = [1  sφ tϑ  cφ tϑ; 0  cφ  -sφ; 0  sφ/cϑ  cφ/cϑ]
//   I ω̇ = τ - ω × I ω,  τ = (l (f4 - f2), l (f3 - f1), k_τ (f1 - f2 + f3 - f4)),  I = diag(Ixx, Iyy, Izz)
//   θ = (m, l, Ixx, Iyy, Izz) [kg, m, kg m², kg m², kg m²]
// Numbers (Luukkonen 2011, table 1): m = 0.468, l = 0.225, Ixx = Iyy = 4.856e-3,
// Izz = 8.801e-3, k_τ = b/k = 1.140e-7 / 2.980e-6 = 0.03826 m; g = 9.81.
// Thrust 0 ≤ f_i ≤ 3 N, a thrust-to-weight ratio of 2.6 (chosen: the source gives no limit).
// Task (chosen): from hover at rest at the origin to hover at (1, 1, 1) m, t_f = 2 s, T = 100
// (Δt = 0.02 s), RK4. Cost ℓ = ½Δt[Σ q (x - x̄)² + 0.1 Σ (f_i - f̄)²], f̄ = m g / 4 (hover),
// q = (1,1,1, 0.1,0.1,0.1, 0.1,0.1,0.1, 0.1,0.1,0.1); Φ = ½ Σ q_f (x - x̄)²,
// q_f = (100,100,100, 10,10,10, 10,10,10, 10,10,10). Initial guess: hover thrust.
#pragma once

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct QuadrotorDynamics {
  static constexpr int kNx = 12, kNu = 4, kNp = 5;
  double gravity = 9.81;           // [m/s²]
  double torque_per_thrust = 0.03826;  // k_τ = b/k [m], Luukkonen 2011

  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    using std::cos;
    using std::sin;
    using std::tan;
    const T &m = p[0], &l = p[1], &Ixx = p[2], &Iyy = p[3], &Izz = p[4];
    const T &phi = x[3], &theta = x[4], &psi = x[5];
    const T &wx = x[9], &wy = x[10], &wz = x[11];
    const T sphi = sin(phi), cphi = cos(phi), sth = sin(theta), cth = cos(theta);
    const T spsi = sin(psi), cpsi = cos(psi);

    const T thrust_per_mass = (u[0] + u[1] + u[2] + u[3]) / m;
    // R e3 for R = Rz(ψ) Ry(ϑ) Rx(φ).
    xdot[0] = x[6];
    xdot[1] = x[7];
    xdot[2] = x[8];
    xdot[6] = (cpsi * sth * cphi + spsi * sphi) * thrust_per_mass;
    xdot[7] = (spsi * sth * cphi - cpsi * sphi) * thrust_per_mass;
    xdot[8] = cth * cphi * thrust_per_mass - gravity;

    const T tth = tan(theta);
    xdot[3] = wx + sphi * tth * wy + cphi * tth * wz;
    xdot[4] = cphi * wy - sphi * wz;
    xdot[5] = (sphi * wy + cphi * wz) / cth;

    const T tau_x = l * (u[3] - u[1]);
    const T tau_y = l * (u[2] - u[0]);
    const T tau_z = torque_per_thrust * (u[0] - u[1] + u[2] - u[3]);
    xdot[9] = (tau_x - (Izz - Iyy) * wy * wz) / Ixx;
    xdot[10] = (tau_y - (Ixx - Izz) * wz * wx) / Iyy;
    xdot[11] = (tau_z - (Iyy - Ixx) * wx * wy) / Izz;
  }
};

struct QuadrotorConstants {
  double mass = 0.468, arm_length = 0.225;             // nominal θ (Luukkonen 2011)
  double Ixx = 4.856e-3, Iyy = 4.856e-3, Izz = 8.801e-3;
  double max_thrust = 3.0;                             // per rotor [N]
  double final_time = 2.0;                             // [s]
  int default_horizon = 100;
};

Problem MakeQuadrotor(const TaskOptions& options = {});

}  // namespace ocp::tasks
