#include "problems/lqr.h"

#include "ocp/autodiff.h"
#include "problems/quadratic_costs.h"

namespace ocp::tasks {

Problem MakeLqr(const TaskOptions& options) {
  const LqrConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, c.final_time);

  DiagonalQuadraticStageCost<4, 2, 1> stage_cost;
  stage_cost.q = {1.0, 1.0, 0.1, 0.1};
  stage_cost.r = {0.1, 0.1};
  stage_cost.dt = grid.time_step;
  DiagonalQuadraticTerminalCost<4, 1> terminal_cost;
  terminal_cost.q = {100.0, 100.0, 10.0, 10.0};

  ProblemDefinition def;
  def.name = "lqr";
  def.state_names = {"p_x [m]", "p_y [m]", "v_x [m/s]", "v_y [m/s]"};
  def.control_names = {"f_x [N]", "f_y [N]"};
  def.parameter_names = {"mass [kg]"};
  def.stages = RepeatStage({MakeAutoDiffDynamics(LqrDynamics{grid.time_step}), MakeAutoDiffStageCost(stage_cost)},
                           grid.horizon);
  def.terminal_cost = MakeAutoDiffTerminalCost(terminal_cost);
  def.x0 = (Vector(4) << 1.0, -1.0, 0.0, 0.5).finished();
  def.theta = Vector::Constant(1, c.mass);
  def.theta_bounds = Bounds::Box(Vector::Constant(1, 0.1), Vector::Constant(1, 10.0));
  def.time_step = grid.time_step;
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
