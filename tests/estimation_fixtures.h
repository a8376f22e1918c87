// Shared test problems: parameter estimation from noiseless states, stated as an OCP whose
// cost tracks the measured states and the known controls, so (U, θ) = (u_meas, θ_true) is the
// exact optimum (cost 0) that every solver must find.
#pragma once

#include <cmath>

#include "ocp/autodiff.h"
#include "ocp/problem.h"
#include "problems/cartpole_estimation.h"
#include "problems/pendulum.h"
#include "problems/quadratic_costs.h"

namespace ocp::testing_fixtures {

// Pendulum data over T stages of dt from x_0 = (0.3, 0) under a two-tone torque, θ = (m, l, b).
inline Problem PendulumEstimation(const Vector& theta_true, const Vector& theta_guess, int T = 80, double dt = 0.05) {
  const auto dynamics = MakeDiscretizedDynamics(tasks::PendulumDynamics{}, Integrator::kRK4, dt);
  Matrix X(2, T + 1), U(1, T);
  X.col(0) << 0.3, 0.0;
  for (int t = 0; t < T; ++t) {
    U(0, t) = 2.0 * std::sin(0.15 * t) + 0.5 * std::cos(0.41 * t);
    dynamics->Evaluate(X.col(t), U.col(t), theta_true, X.col(t + 1));
  }
  ProblemDefinition def;
  def.name = "pendulum_estimation";
  for (int t = 0; t < T; ++t) {
    tasks::DiagonalQuadraticStageCost<2, 1, 3> cost;
    cost.q = {100.0, 10.0};
    cost.r = {10.0};
    cost.x_ref = {X(0, t), X(1, t)};
    cost.u_ref = {U(0, t)};
    def.stages.push_back({dynamics, MakeAutoDiffStageCost(cost)});
  }
  tasks::DiagonalQuadraticTerminalCost<2, 3> terminal;
  terminal.q = {100.0, 10.0};
  terminal.x_ref = {X(0, T), X(1, T)};
  def.terminal_cost = MakeAutoDiffTerminalCost(terminal);
  def.x0 = X.col(0);
  def.theta = theta_guess;
  def.theta_bounds = Bounds::Box((Vector(3) << 0.1, 0.2, 0.0).finished(), (Vector(3) << 10.0, 5.0, 2.0).finished());
  def.initial_controls = U;
  def.time_step = dt;
  return Problem(def);
}

// Cartpole data over T stages of dt, θ = (m_c, m_p, l): the registered task's construction.
inline Problem CartpoleEstimation(const Vector& theta_true, const Vector& theta_guess, int T = 100, double dt = 0.02) {
  return tasks::MakeCartpoleEstimation(theta_true, theta_guess, T, dt);
}

}  // namespace ocp::testing_fixtures
