#include "problems/cartpole.h"

#include <cmath>

#include "ocp/autodiff.h"
#include "problems/quadratic_costs.h"

namespace ocp::tasks {

Problem MakeCartpole(const TaskOptions& options) {
  const CartpoleConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, c.final_time);

  DiagonalQuadraticStageCost<4, 1, 3> stage_cost;
  stage_cost.q = {1.0, 1.0, 0.1, 0.1};
  stage_cost.r = {0.01};
  stage_cost.dt = grid.time_step;
  DiagonalQuadraticTerminalCost<4, 3> terminal_cost;
  terminal_cost.q = {100.0, 100.0, 10.0, 10.0};

  ProblemDefinition def;
  def.name = "cartpole";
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

}  // namespace ocp::tasks
