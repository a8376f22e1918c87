// brachistochrone: minimum-time descent of a bead under gravity to the vertical line x = 1,
// final height free, with the final time as the parameter θ = (t_f) (free-final-time problem).
//
//   state x = (x, y, v) [ft, ft, ft/s], y positive downward; control γ = path angle below the
//   horizontal [rad];   ẋ = v cos γ,  ẏ = v sin γ,  v̇ = g sin γ   (Bryson & Ho, Applied Optimal
//   Control, §2.7), from rest at the origin.
//   Time is normalised, τ = t / t_f ∈ [0, 1], so the stage map integrates dz/dτ = t_f f(z, γ)
//   over Δτ = 1/T: every stage's duration is a function of θ.
//   Cost Φ = t_f + ½ w (x_T - 1)², w = 1e6: the terminal condition x(t_f) = 1 as a stiff penalty
//   (it moves the optimum by about 0.156·(0.078/w) ≈ 1e-8 in t_f). No stage cost.
//   brachistochrone_constrained: Φ = t_f and x(t_f) = 1 as a terminal equality constraint
//   (for the augmented-Lagrangian shooting solvers and the transcription solvers).
// Reference: the optimal path is a cycloid meeting x = 1 horizontally, t_f = √(π/g) =
// 0.3124801307 s for g = 32.174 ft/s². Initial guess (chosen): t_f = 0.5, γ = 0.5 rad.
// T = 40 (chosen), RK4.
#pragma once

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

// In physical time; the task scales it by t_f (free_final_time.h).
struct BrachistochroneDynamics {
  static constexpr int kNx = 3, kNu = 1, kNp = 0;
  double gravity = 32.174;  // [ft/s²]

  template <class T>
  void operator()(const T* x, const T* u, const T*, T* xdot) const {
    using std::cos;
    using std::sin;
    const T s = sin(u[0]), c = cos(u[0]);
    xdot[0] = x[2] * c;
    xdot[1] = x[2] * s;
    xdot[2] = gravity * s;
  }
};

struct BrachistochroneConstants {
  double target_x = 1.0;            // [ft]
  double penalty = 1e6;             // w
  double initial_final_time = 0.5;  // guess for θ [s]
  double initial_angle = 0.5;       // guess for γ [rad]
  int default_horizon = 40;
  // Continuous optimum √(π x_f / g).
  static double OptimalFinalTime(double gravity = 32.174, double target_x = 1.0);
};

Problem MakeBrachistochrone(const TaskOptions& options = {});
Problem MakeBrachistochroneConstrained(const TaskOptions& options = {});

}  // namespace ocp::tasks
