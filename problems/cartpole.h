// cartpole: force-limited swing-up of a pole on a cart, with the dynamics of seed
// 001_8cd9000c28db4aa9.txt ("Non-linear Dynamics of Cart Pole"): uniform pole of half-length l,
// I_com = (1/12) m_p (2l)², angle ϑ from the upward vertical.
//
//   state x = (a, ϑ, ȧ, ϑ̇) [m, rad, m/s, rad/s], ϑ = 0 upright; control u = cart force [N]
//   ϑ̈ = [g sin ϑ - cos ϑ (u + m_p l ϑ̇² sin ϑ)/(m_c + m_p)] / [l (4/3 - m_p cos²ϑ/(m_c + m_p))]
//   ä = (u + m_p l ϑ̇² sin ϑ)/(m_c + m_p) - m_p l cos ϑ ϑ̈/(m_c + m_p)
//   θ = (m_c, m_p, l): cart mass [kg], pole mass [kg], pole half-length [m]
// Numbers: m_c = 1.0 kg, m_p = 0.1 kg, l = 0.5 m, g = 9.8 m/s², |u| ≤ 10 N: the classic
// cart-pole of Barto, Sutton & Anderson (1983), whose equations the seed derives.
// t_f = 4 s, T = 80 (Δt = 0.05 s), RK4 (chosen). Start hanging down at rest, x_0 = (0, π, 0, 0);
// target upright at the origin. Cost (chosen): ℓ = ½Δt[a² + ϑ² + 0.1(ȧ² + ϑ̇²) + 0.01 u²],
// Φ = ½[100(a² + ϑ²) + 10(ȧ² + ϑ̇²)]. Initial guess u = 0.
#pragma once

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct CartpoleDynamics {
  static constexpr int kNx = 4, kNu = 1, kNp = 3;
  double gravity = 9.8;  // [m/s²], Barto et al. 1983

  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    using std::cos;
    using std::sin;
    const T& mc = p[0];
    const T& mp = p[1];
    const T& l = p[2];
    const T s = sin(x[1]), c = cos(x[1]);
    const T total = mc + mp;
    const T push = (u[0] + mp * l * x[3] * x[3] * s) / total;
    const T theta_dd = (gravity * s - c * push) / (l * (4.0 / 3.0 - mp * c * c / total));
    xdot[0] = x[2];
    xdot[1] = x[3];
    xdot[2] = push - mp * l * c * theta_dd / total;
    xdot[3] = theta_dd;
  }
};

struct CartpoleConstants {
  double cart_mass = 1.0, pole_mass = 0.1, half_length = 0.5;  // nominal θ
  double force_limit = 10.0;                                   // [N]
  double final_time = 4.0;                                     // [s]
  int default_horizon = 80;
  int long_horizon_default = 400;  // cartpole_long: 20 s at the same Δt
};

Problem MakeCartpole(const TaskOptions& options = {});
// cartpole_long: the same swing-up at the fixed step Δt = t_f / 80 = 0.05 s, so the horizon sets
// the final time (default T = 400: 20 s) — the long-horizon case where a swing-up found at the end
// of the horizon moves earlier by about a stage per iteration, and horizon continuation (solve a
// short horizon, extend it with a stabilising tail) is the remedy.
Problem MakeCartpoleLongHorizon(const TaskOptions& options = {});

}  // namespace ocp::tasks
