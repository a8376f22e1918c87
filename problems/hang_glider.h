// hang_glider: range of a hang glider through a thermal (COPS 3.0, Dolan, Moré & Munson 2004,
// §11; Bulirsch, Nerz, Pesch & von Stryk 1993):
//   ẋ = v_x,  ẏ = v_y,  m v̇_x = −L w/v − D v_x/v,  m v̇_y = L v_x/v − D w/v − m g,
//   the updraft u_a(x) = u_c (1 − r) e^(−r),  r = (x/r_0 − 2.5)²,  w = v_y − u_a,  v = √(v_x² + w²),
//   L = ½ c_L ρ S v²,  D = ½ (c_0 + k c_L²) ρ S v²,  0 ≤ c_L ≤ 1.4,  x ≥ 0,  v_x ≥ 0,
//   (x, y, v_x, v_y)(0) = (0, 1000, 13.23, −1.288),  (y, v_x, v_y)(t_f) = (900, 13.23, −1.288),
//   t_f free,  max x(t_f);  m = 100, g = 9.81, u_c = 2.5, r_0 = 100, c_0 = 0.034, k = 0.069662,
//   S = 14, ρ = 1.13 (SI units).
// Published: x(t_f) = 1248.03 m (Bulirsch et al.; the continuous problem). The RK4 grid here
// gives 1247.696 (T = 100), 1247.955 (200), 1247.981 (400), and 1247.236 at T = 50, whose stages
// are integrated in two RK4 steps each: below T = 100 every stage takes ceil(100 / T) steps, since
// one step of t_f / 50 let every solver gain range from the integration error (hang_glider.cpp);
// with explicit Euler, ceil(1600 / T) steps.
// x = (x, y, v_x, v_y); θ = (t_f): normalised time τ ∈ [0, 1], the dynamics scaled by t_f, RK4,
// T = 100 (chosen); Φ = −x(t_f), the final conditions a terminal equality. Initial guess: c_L = 1
// and t_f = 100 s, a glide whose rollout every solver can start from (COPS starts from t_f = 1
// with a state guess, a guess for the solvers whose states are variables only).
#pragma once

#include <cmath>

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct HangGliderConstants {
  double mass = 100.0, gravity = 9.81, updraft = 2.5, thermal_radius = 100.0;
  double drag_zero_lift = 0.034, drag_induced = 0.069662, wing_area = 14.0, air_density = 1.13;
  double lift_max = 1.4;
  double y0 = 1000.0, y_final = 900.0, vx = 13.23, vy = -1.288;  // v_x, v_y at both ends
  int default_horizon = 100;
  double published_range = 1248.03;  // [m], Bulirsch, Nerz, Pesch & von Stryk 1993
};

// ẋ = f(x, c_L) in physical time (free_final_time.h scales it by t_f).
struct HangGliderDynamics {
  static constexpr int kNx = 4, kNu = 1, kNp = 0;
  HangGliderConstants c;
  template <class T>
  void operator()(const T* x, const T* u, const T*, T* xdot) const {
    using std::exp;
    using std::sqrt;
    const T r = (x[0] / c.thermal_radius - 2.5) * (x[0] / c.thermal_radius - 2.5);
    const T updraft = c.updraft * (1.0 - r) * exp(-r);
    const T vx = x[2], w = x[3] - updraft;
    const T v2 = vx * vx + w * w, v = sqrt(v2);
    const T dynamic_pressure = 0.5 * c.air_density * c.wing_area * v2;
    const T lift = u[0] * dynamic_pressure;
    const T drag = (c.drag_zero_lift + c.drag_induced * u[0] * u[0]) * dynamic_pressure;
    xdot[0] = vx;
    xdot[1] = x[3];
    xdot[2] = (-lift * w - drag * vx) / (c.mass * v);
    xdot[3] = (lift * vx - drag * w) / (c.mass * v) - c.gravity;
  }
};

Problem MakeHangGlider(const TaskOptions& options = {});

}  // namespace ocp::tasks
