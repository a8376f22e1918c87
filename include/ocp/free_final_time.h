// Free final time: a task written in physical time t ∈ [0, t_f] with t_f free, put on a fixed
// grid of normalised time τ = t / t_f ∈ [0, 1] (T stages of Δτ = 1/T) with θ = (t_f, φ), t_f first
// and the model's own parameters φ after it:
//   dx/dτ = t_f f(x, u; φ),                 stage cost ∫ t_f ℓ(x, u; φ) dτ (running_cost.h),
//   terminal models written on (x; φ) are lifted to (x; θ); Φ = t_f is FinalTimeCost.
// Every stage's duration t_f/T is then a function of θ, which PDDP, Ipopt and the SQP optimise like
// any parameter. The scaling lives here once (switching_time.h scales each mode by its duration
// the same way).
//
//   ProblemDefinition def;
//   def.stages = FreeFinalTimeStages(Rocket{}, Fuel{}, Integrator::kRK4, 100);
//   def.terminal_cost = MakeAutoDiffTerminalCost(FinalTimeCost<Rocket::kNx, 1>{});
//   def.theta = Vector::Constant(1, 2.0);  // the t_f guess; bound it below by a positive time
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ocp/autodiff.h"
#include "ocp/problem.h"
#include "ocp/running_cost.h"

namespace ocp {

// dx/dτ = t_f f(x, u; φ) for θ = (t_f, φ).
template <class Model>
struct FinalTimeScaled {
  static constexpr int kNx = Model::kNx, kNu = Model::kNu, kNp = 1 + Model::kNp;
  Model f;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    f(x, u, p + 1, xdot);
    for (int i = 0; i < kNx; ++i) xdot[i] *= p[0];
  }
};

// t_f ℓ(x, u; φ): a running cost per unit of physical time, per unit of τ.
template <class Running>
struct FinalTimeScaledCost {
  static constexpr int kNx = Running::kNx, kNu = Running::kNu, kNp = 1 + Running::kNp;
  Running l;
  template <class T>
  T operator()(const T* x, const T* u, const T* p) const {
    return p[0] * l(x, u, p + 1);
  }
};

// A terminal cost Φ(x; φ) seen as one of (x; θ).
template <class Terminal>
struct TerminalCostOnPhysicalParameters {
  static constexpr int kNx = Terminal::kNx, kNp = 1 + Terminal::kNp;
  Terminal phi;
  template <class T>
  T operator()(const T* x, const T* p) const {
    return phi(x, p + 1);
  }
};

// A terminal constraint or inequality c(x; φ) seen as one of (x; θ).
template <class Terminal>
struct TerminalConstraintOnPhysicalParameters {
  static constexpr int kNc = Terminal::kNc, kNx = Terminal::kNx, kNp = 1 + Terminal::kNp;
  Terminal c;
  template <class T>
  void operator()(const T* x, const T* p, T* out) const {
    c(x, p + 1, out);
  }
};

// Φ = t_f: the minimum-time cost (θ_0 = t_f).
template <int NX, int NP>
struct FinalTimeCost {
  static constexpr int kNx = NX, kNp = NP;
  static constexpr bool kConstantHessian = true;
  template <class T>
  T operator()(const T*, const T* p) const {
    return p[0];
  }
};

// Φ = −x_I(t_f): maximise one terminal state (an altitude, a range) on a free final time.
template <int NX, int NP, int I>
struct MaximizeTerminalState {
  static_assert(I >= 0 && I < NX, "the state index must be below NX");
  static constexpr int kNx = NX, kNp = NP;
  static constexpr bool kConstantHessian = true;
  template <class T>
  T operator()(const T* x, const T*) const {
    return -x[I];
  }
};

namespace free_final_time_internal {
template <int NX, int NU, int NP>
struct NoRunningCost {
  static constexpr int kNx = NX, kNu = NU, kNp = NP;
  static constexpr bool kConstantHessian = true;
  template <class T>
  T operator()(const T*, const T*, const T*) const {
    return T(0.0);
  }
};
inline void CheckHorizon(int horizon) {
  if (horizon < 1) throw InvalidProblemError("horizon", "a free-final-time problem needs T >= 1, got " + std::to_string(horizon));
}
}  // namespace free_final_time_internal

// T stages over τ ∈ [0, 1] of dynamics f (physical time, parameters φ) and running cost ℓ, both
// scaled by t_f: θ = (t_f, φ), each stage integrated in `steps` steps (IntegrateSteps). Throws
// InvalidProblemError for T < 1, steps < 1 or a bad integrator.
template <class Dynamics, class Running>
std::vector<Stage> FreeFinalTimeStages(const Dynamics& f, const Running& running, Integrator integrator, int horizon,
                                       int steps = 1) {
  free_final_time_internal::CheckHorizon(horizon);
  const double dtau = 1.0 / horizon;
  const Stage stage{MakeDiscretizedDynamics(FinalTimeScaled<Dynamics>{f}, integrator, dtau, steps),
                    MakeIntegratedRunningCost(FinalTimeScaled<Dynamics>{f}, FinalTimeScaledCost<Running>{running},
                                              integrator, dtau, steps)};
  return std::vector<Stage>(horizon, stage);
}
// The same with no running cost (a Mayer problem: minimum time, a terminal objective).
template <class Dynamics>
std::vector<Stage> FreeFinalTimeStages(const Dynamics& f, Integrator integrator, int horizon, int steps = 1) {
  free_final_time_internal::CheckHorizon(horizon);
  using NoCost = free_final_time_internal::NoRunningCost<Dynamics::kNx, Dynamics::kNu, 1 + Dynamics::kNp>;
  const Stage stage{MakeDiscretizedDynamics(FinalTimeScaled<Dynamics>{f}, integrator, 1.0 / horizon, steps),
                    MakeAutoDiffStageCost(NoCost{})};
  return std::vector<Stage>(horizon, stage);
}

// Physical times t_k = t_f k / T of the states x_0..x_T.
inline Vector PhysicalTimes(double final_time, int horizon) {
  return Vector::LinSpaced(horizon + 1, 0.0, final_time);
}

}  // namespace ocp
