#include "problems/quadrotor.h"

#include "ocp/autodiff.h"
#include "problems/quadratic_costs.h"

namespace ocp::tasks {

Problem MakeQuadrotor(const TaskOptions& options) {
  const QuadrotorConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, c.final_time);
  const double hover = c.mass * QuadrotorDynamics{}.gravity / 4.0;
  const std::array<double, 12> target = {1.0, 1.0, 1.0, 0, 0, 0, 0, 0, 0, 0, 0, 0};

  DiagonalQuadraticStageCost<12, 4, 5> stage_cost;
  stage_cost.q = {1, 1, 1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  stage_cost.r = {0.1, 0.1, 0.1, 0.1};
  stage_cost.x_ref = target;
  stage_cost.u_ref = {hover, hover, hover, hover};
  stage_cost.dt = grid.time_step;
  DiagonalQuadraticTerminalCost<12, 5> terminal_cost;
  terminal_cost.q = {100, 100, 100, 10, 10, 10, 10, 10, 10, 10, 10, 10};
  terminal_cost.x_ref = target;

  ProblemDefinition def;
  def.name = "quadrotor";
  def.state_names = {"x [m]", "y [m]", "z [m]", "roll [rad]", "pitch [rad]", "yaw [rad]", "v_x [m/s]", "v_y [m/s]", "v_z [m/s]", "roll rate [rad/s]", "pitch rate [rad/s]", "yaw rate [rad/s]"};
  def.control_names = {"thrust 1 [N]", "thrust 2 [N]", "thrust 3 [N]", "thrust 4 [N]"};
  def.parameter_names = {"mass [kg]", "arm [m]", "Ixx [kg m^2]", "Iyy [kg m^2]", "Izz [kg m^2]"};
  def.stages = RepeatStage({MakeDiscretizedDynamics(QuadrotorDynamics{}, options.integrator, grid.time_step),
                            MakeAutoDiffStageCost(stage_cost)},
                           grid.horizon);
  def.terminal_cost = MakeAutoDiffTerminalCost(terminal_cost);
  def.x0 = Vector::Zero(12);
  def.theta = (Vector(5) << c.mass, c.arm_length, c.Ixx, c.Iyy, c.Izz).finished();
  def.theta_bounds = Bounds::Box((Vector(5) << 0.1, 0.05, 1e-4, 1e-4, 1e-4).finished(),
                                 (Vector(5) << 5.0, 1.0, 0.1, 0.1, 0.1).finished());
  def.control_bounds = Bounds::Box(Vector::Zero(4), Vector::Constant(4, c.max_thrust));
  def.initial_controls = Matrix::Constant(4, grid.horizon, hover);
  def.time_step = grid.time_step;
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
