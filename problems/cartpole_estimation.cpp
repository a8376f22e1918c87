#include "problems/cartpole_estimation.h"

#include <cmath>

#include "ocp/autodiff.h"
#include "problems/cartpole.h"
#include "problems/quadratic_costs.h"

namespace ocp::tasks {

Problem MakeCartpoleEstimation(const Vector& theta_true, const Vector& theta_guess, int samples, double time_step,
                               Integrator integrator) {
  if (samples < 1) throw InvalidProblemError("horizon", "the estimation needs at least one sample");
  const auto dynamics = MakeDiscretizedDynamics(CartpoleDynamics{}, integrator, time_step);
  Matrix X(4, samples + 1), U(1, samples);
  X.col(0) << 0.0, 0.4, 0.0, 0.0;
  for (int t = 0; t < samples; ++t) {
    U(0, t) = 4.0 * std::sin(0.2 * t) + 2.0 * std::cos(0.53 * t);
    dynamics->Evaluate(X.col(t), U.col(t), theta_true, X.col(t + 1));
  }
  ProblemDefinition def;
  def.name = "cartpole_estimation";
  for (int t = 0; t < samples; ++t) {
    DiagonalQuadraticStageCost<4, 1, 3> cost;
    cost.q = {100.0, 100.0, 10.0, 10.0};
    cost.r = {10.0};
    for (int i = 0; i < 4; ++i) cost.x_ref[i] = X(i, t);
    cost.u_ref = {U(0, t)};
    def.stages.push_back({dynamics, MakeAutoDiffStageCost(cost)});
  }
  DiagonalQuadraticTerminalCost<4, 3> terminal;
  terminal.q = {100.0, 100.0, 10.0, 10.0};
  for (int i = 0; i < 4; ++i) terminal.x_ref[i] = X(i, samples);
  def.terminal_cost = MakeAutoDiffTerminalCost(terminal);
  def.x0 = X.col(0);
  def.theta = theta_guess;
  def.theta_bounds = Bounds::Box((Vector(3) << 0.1, 0.01, 0.05).finished(), (Vector(3) << 10.0, 5.0, 2.0).finished());
  def.initial_controls = U;
  def.time_step = time_step;
  return Problem(std::move(def));
}

Problem MakeCartpoleEstimation(const TaskOptions& options) {
  const CartpoleEstimationConstants c;
  const CartpoleConstants cartpole;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, c.window);
  const Vector theta_true = (Vector(3) << cartpole.cart_mass, cartpole.pole_mass, cartpole.half_length).finished();
  return MakeCartpoleEstimation(theta_true, (Vector(3) << 1.3, 0.15, 0.4).finished(), grid.horizon, grid.time_step,
                                options.integrator);
}

}  // namespace ocp::tasks
