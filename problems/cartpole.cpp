#include "problems/cartpole.h"

#include <cmath>
#include <string>

#include "ocp/autodiff.h"
#include "problems/quadratic_costs.h"

namespace ocp::tasks {

namespace {

// The swing-up on a given grid (the two tasks differ only in how the horizon sets it).
Problem MakeCartpoleOnGrid(const TaskOptions& options, const TaskGrid& grid, const std::string& name) {
  const CartpoleConstants c;

  DiagonalQuadraticStageCost<4, 1, 3> stage_cost;
  stage_cost.q = {1.0, 1.0, 0.1, 0.1};
  stage_cost.r = {0.01};
  stage_cost.dt = grid.time_step;
  DiagonalQuadraticTerminalCost<4, 3> terminal_cost;
  terminal_cost.q = {100.0, 100.0, 10.0, 10.0};

  ProblemDefinition def;
  def.name = name;
  def.state_names = {"cart position [m]", "pole angle [rad]", "cart velocity [m/s]", "pole rate [rad/s]"};
  def.control_names = {"cart force [N]"};
  def.parameter_names = {"cart mass [kg]", "pole mass [kg]", "pole half-length [m]"};
  def.stages = RepeatStage({MakeDiscretizedDynamics(CartpoleDynamics{}, options.integrator, grid.time_step),
                            MakeAutoDiffStageCost(stage_cost)},
                           grid.horizon);
  def.terminal_cost = MakeAutoDiffTerminalCost(terminal_cost);
  def.x0 = (Vector(4) << 0.0, M_PI, 0.0, 0.0).finished();
  def.theta = (Vector(3) << c.cart_mass, c.pole_mass, c.half_length).finished();
  def.theta_bounds = Bounds::Box((Vector(3) << 0.1, 0.01, 0.05).finished(), (Vector(3) << 10.0, 5.0, 2.0).finished());
  def.control_bounds = Bounds::Box(Vector::Constant(1, -c.force_limit), Vector::Constant(1, c.force_limit));
  def.time_step = grid.time_step;
  return Problem(std::move(def));
}

}  // namespace

Problem MakeCartpole(const TaskOptions& options) {
  const CartpoleConstants c;
  return MakeCartpoleOnGrid(options, ResolveTimeGrid(options, c.default_horizon, c.final_time), "cartpole");
}

Problem MakeCartpoleLongHorizon(const TaskOptions& options) {
  const CartpoleConstants c;
  const TaskGrid grid = ResolveFixedStepGrid(options, c.long_horizon_default, c.final_time / c.default_horizon);
  return MakeCartpoleOnGrid(options, grid, "cartpole_long");
}

}  // namespace ocp::tasks
