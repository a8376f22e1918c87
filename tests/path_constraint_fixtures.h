// Small problems with inequalities that mix state, control and parameter, shared by the
// transcription derivative test, the augmented-Lagrangian test and the terminal-inequality test.
#pragma once

#include "ocp/autodiff.h"
#include "ocp/problem.h"
#include "ocp/running_cost.h"

namespace ocp::fixtures {

// A double integrator pushed from (−1, 0) to rest, with a mixed state-control path inequality
// v + 0.1 u ≤ 0.3 θ whose slack θ has a price: the optimum trades the two, so θ, x and u meet
// in the constraint (and θ also sits in the dynamics-free terminal cost).
struct DoubleIntegrator {
  static constexpr int kNx = 2, kNu = 1, kNp = 1;
  template <class T>
  void operator()(const T* x, const T* u, const T*, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0];
  }
};
struct Effort {
  static constexpr int kNx = 2, kNu = 1, kNp = 1;
  double dt;
  template <class T>
  T operator()(const T* x, const T* u, const T*) const {
    return 0.5 * dt * (x[0] * x[0] + x[1] * x[1] + 0.1 * u[0] * u[0]);
  }
};
struct PricedSlack {
  static constexpr int kNx = 2, kNp = 1;
  template <class T>
  T operator()(const T* x, const T* p) const {
    return 5.0 * (x[0] * x[0] + x[1] * x[1]) + 0.5 * p[0] * p[0];
  }
};
struct SpeedLimit {
  static constexpr int kNc = 1, kNx = 2, kNu = 1, kNp = 1;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* g) const {
    g[0] = x[1] + 0.1 * u[0] - 0.3 * p[0];
  }
};
inline Problem MixedConstraintProblem() {
  const int T = 60;
  const double dt = 3.0 / T;
  ProblemDefinition def;
  def.name = "mixed_speed_limit";
  def.stages.assign(T, Stage{MakeDiscretizedDynamics(DoubleIntegrator{}, Integrator::kRK4, dt),
                             MakeAutoDiffStageCost(Effort{dt}), MakeAutoDiffPathConstraint(SpeedLimit{})});
  def.terminal_cost = MakeAutoDiffTerminalCost(PricedSlack{});
  def.x0 = (Vector(2) << -1.0, 0.0).finished();
  def.theta = Vector::Constant(1, 1.0);
  def.theta_bounds = Bounds::Box(Vector::Constant(1, 0.0), Vector::Constant(1, 10.0));
  return Problem(std::move(def));
}

// A double integrator from rest on t ∈ [0, 1], J = ½∫u² dt + ε(θ − 3/2)² (ε = 0.01), with two
// terminal inequalities h(x_T; θ) ≤ 0: reach at least θ², h1 = θ² − x_T, and arrive no faster
// than 1, h2 = v_T² − 1; θ ∈ [1, 2]. Continuous optimum: both h active and θ on its lower
// bound (the price ε is too small to hold it up): x(1) = v(1) = 1, u = 4 − 6t, J = 2 + ε/4.
struct Thrust {
  static constexpr int kNx = 2, kNu = 1, kNp = 1;
  template <class T>
  T operator()(const T*, const T* u, const T*) const {
    return 0.5 * u[0] * u[0];
  }
};
struct ThetaPrice {
  static constexpr int kNx = 2, kNp = 1;
  template <class T>
  T operator()(const T*, const T* p) const {
    return 0.01 * (p[0] - 1.5) * (p[0] - 1.5);
  }
};
struct FarEnoughSlowEnough {
  static constexpr int kNc = 2, kNx = 2, kNp = 1;
  template <class T>
  void operator()(const T* x, const T* p, T* h) const {
    h[0] = p[0] * p[0] - x[0];
    h[1] = x[1] * x[1] - 1.0;
  }
};
constexpr double kTerminalInequalityOptimum = 2.0 + 0.01 / 4.0;
inline Problem TerminalInequalityProblem(int T = 50) {
  const double dt = 1.0 / T;
  ProblemDefinition def;
  def.name = "far_enough_slow_enough";
  def.stages.assign(T, Stage{MakeDiscretizedDynamics(DoubleIntegrator{}, Integrator::kRK4, dt),
                             MakeIntegratedRunningCost(DoubleIntegrator{}, Thrust{}, Integrator::kRK4, dt)});
  def.terminal_cost = MakeAutoDiffTerminalCost(ThetaPrice{});
  def.terminal_inequality = MakeAutoDiffTerminalConstraint(FarEnoughSlowEnough{});
  def.x0 = Vector::Zero(2);
  def.theta = Vector::Constant(1, 1.5);
  def.theta_bounds = Bounds::Box(Vector::Constant(1, 1.0), Vector::Constant(1, 2.0));
  def.time_step = dt;
  return Problem(std::move(def));
}

}  // namespace ocp::fixtures
