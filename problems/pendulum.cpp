#include "problems/pendulum.h"

#include <cmath>

#include "ocp/autodiff.h"
#include "problems/quadratic_costs.h"

namespace ocp::tasks {

Problem MakePendulum(const TaskOptions& options) {
  const PendulumConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, c.final_time);

  DiagonalQuadraticStageCost<2, 1, 3> stage_cost;
  stage_cost.q = {1.0, 0.1};
  stage_cost.r = {0.1};
  stage_cost.x_ref = {M_PI, 0.0};
  stage_cost.dt = grid.time_step;
  DiagonalQuadraticTerminalCost<2, 3> terminal_cost;
  terminal_cost.q = {100.0, 10.0};
  terminal_cost.x_ref = {M_PI, 0.0};

  ProblemDefinition def;
  def.name = "pendulum";
  def.state_names = {"angle [rad]", "rate [rad/s]"};
  def.control_names = {"torque [N m]"};
  def.parameter_names = {"mass [kg]", "length [m]", "damping [N m s/rad]"};
  def.stages = RepeatStage({MakeDiscretizedDynamics(PendulumDynamics{}, options.integrator, grid.time_step),
                            MakeAutoDiffStageCost(stage_cost)},
                           grid.horizon);
  def.terminal_cost = MakeAutoDiffTerminalCost(terminal_cost);
  def.x0 = Vector::Zero(2);
  def.theta = (Vector(3) << c.mass, c.length, c.damping).finished();
  // Physically meaningful ranges for estimation: positive mass and length, non-negative damping.
  def.theta_bounds = Bounds::Box((Vector(3) << 0.1, 0.2, 0.0).finished(), (Vector(3) << 10.0, 5.0, 2.0).finished());
  def.control_bounds = Bounds::Box(Vector::Constant(1, -c.torque_limit), Vector::Constant(1, c.torque_limit));
  def.time_step = grid.time_step;
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
