// switched_lq: the two-mode switched linear-quadratic problem of Xu & Antsaklis ("Optimal
// control of switched systems based on parameterization of the switching instants", IEEE TAC
// 2004, example 1; OCS2's "EXP0"), with the switching time as the parameter θ = (t1).
//
//   mode 1 on [0, t1]:  ẋ = A1 x + B1 u,  A1 = [0.6 1.2; -0.8 3.4], B1 = (1, 1)
//   mode 2 on [t1, 2]:  ẋ = A2 x + B2 u,  A2 = [4 3; -1 0],        B2 = (2, -1)
//   x(0) = (0, 2),  J = ½(x1(2) - 4)² + ½(x2(2) - 2)² + ½∫_0^2 ((x2 - 2)² + u²) dt
// Published optimum: t1 ≈ 0.18967, J ≈ 9.7665.
// Discretisation: each mode gets T/2 stages in normalised time τ ∈ [0, 1] with step 1/(T/2),
// its dynamics scaled by the mode's duration (t1 or 2 - t1) — the switching-time form
// x⁺ = x + θ_i f^(i) Δτ of DESIGN.md §2, integrated by RK4. The running cost is integrated along
// the same RK4 steps (running_cost.h: the value a cost state q̇ = ½((x2 - 2)² + u²) would have,
// accurate to the discretisation, unlike a rectangle rule), and Φ = the terminal terms. Initial guess (chosen): t1 = 1, u = 0.
#pragma once

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

// One mode in normalised time: dx/dτ = d (A x + B u), d = t1 or 2 - t1.
struct SwitchedLqMode {
  static constexpr int kNx = 2, kNu = 1, kNp = 1;
  double a11, a12, a21, a22, b1, b2;  // the mode's A and B
  bool first;                         // mode 1 lasts t1, mode 2 lasts 2 - t1
  double total_time = 2.0;

  template <class T>
  T Duration(const T* p) const {
    return first ? T(p[0]) : T(total_time - p[0]);
  }
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    const T duration = Duration(p);
    xdot[0] = duration * (a11 * x[0] + a12 * x[1] + b1 * u[0]);
    xdot[1] = duration * (a21 * x[0] + a22 * x[1] + b2 * u[0]);
  }
};

// The running cost per unit of normalised time: d · ½((x2 - 2)² + u²).
struct SwitchedLqRunning {
  static constexpr int kNx = 2, kNu = 1, kNp = 1;
  SwitchedLqMode mode;
  template <class T>
  T operator()(const T* x, const T* u, const T* p) const {
    const T e = x[1] - 2.0;
    return mode.Duration(p) * (0.5 * (e * e + u[0] * u[0]));
  }
};

struct SwitchedLqConstants {
  double initial_switch_time = 1.0;  // guess for θ
  int default_horizon = 200;         // 100 stages per mode
  double reference_switch_time = 0.18967, reference_cost = 9.7665;  // Xu & Antsaklis 2004
};

Problem MakeSwitchedLq(const TaskOptions& options = {});

}  // namespace ocp::tasks
