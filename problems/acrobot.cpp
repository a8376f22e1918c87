#include "problems/acrobot.h"

#include <cmath>

#include "ocp/autodiff.h"
#include "problems/quadratic_costs.h"

namespace ocp::tasks {

Problem MakeAcrobot(const TaskOptions& options) {
  const AcrobotConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, c.final_time);

  DiagonalQuadraticStageCost<4, 1, 4> stage_cost;
  stage_cost.q = {1.0, 1.0, 0.1, 0.1};
  stage_cost.r = {0.01};
  stage_cost.x_ref = {M_PI, 0.0, 0.0, 0.0};
  stage_cost.dt = grid.time_step;
  DiagonalQuadraticTerminalCost<4, 4> terminal_cost;
  terminal_cost.q = {100.0, 100.0, 10.0, 10.0};
  terminal_cost.x_ref = {M_PI, 0.0, 0.0, 0.0};

  ProblemDefinition def;
  def.name = "acrobot";
  def.state_names = {"shoulder angle q1 [rad]", "elbow angle q2 [rad]", "shoulder rate [rad/s]", "elbow rate [rad/s]"};
  def.control_names = {"elbow torque [N m]"};
  def.parameter_names = {"m1 [kg]", "m2 [kg]", "l1 [m]", "l2 [m]"};
  def.stages = RepeatStage({MakeDiscretizedDynamics(AcrobotDynamics{}, options.integrator, grid.time_step),
                            MakeAutoDiffStageCost(stage_cost)},
                           grid.horizon);
  def.terminal_cost = MakeAutoDiffTerminalCost(terminal_cost);
  def.x0 = Vector::Zero(4);
  def.theta = (Vector(4) << c.m1, c.m2, c.l1, c.l2).finished();
  def.theta_bounds = Bounds::Box(Vector::Constant(4, 0.1), Vector::Constant(4, 10.0));
  def.control_bounds = Bounds::Box(Vector::Constant(1, -c.torque_limit), Vector::Constant(1, c.torque_limit));
  def.time_step = grid.time_step;
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
