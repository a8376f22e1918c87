#include "mpc/ant_scenario.h"

#include <cmath>

#include "problems/ant.h"

namespace ocp {

AdaptiveMpcScenario MakeAntAdaptiveScenario(const AntScenarioOptions& options) {
  const tasks::AntConstants c;
  const double dt = c.frame_skip * c.step;
  const tasks::AntTask task = tasks::MakeAntTask();
  const Eigen::Vector3d p_ref = task.q_ref.head<3>();
  AdaptiveMpcScenario s;
  s.name = "ant_adaptive";
  s.model = task.dynamics;
  // the torso's height weighted 100 (the task's ℓ: 10, Φ: 0): with the task's weights a 5 kg
  // torso is let down onto the ground, by the oracle too (measured: 10.6 cm below standing)
  s.stage_cost = tasks::MakeAntStageCost(dt, c.goal_x, p_ref, 100.0);
  s.terminal_cost = tasks::MakeAntTerminalCost(c.goal_x, p_ref, 100.0);
  s.control_bounds = Bounds::Box(Vector::Constant(c.nu, -1.0), Vector::Constant(c.nu, 1.0));
  s.initial_control = Vector::Zero(c.nu);
  s.theta_bounds = Bounds::Box(Vector::Constant(1, 0.5), Vector::Constant(1, 20.0));
  s.theta_true = Vector::Constant(1, options.true_torso_mass);
  s.theta_initial = Vector::Constant(1, c.torso_mass);
  s.x0 = task.x0;
  s.steps = options.steps;
  s.plan_horizon = 15;
  s.estimation_window = 10;
  s.min_window = 4;
  s.time_step = dt;
  s.measurement_noise = options.measurement_noise;
  s.seed = options.seed;
  const int nx = c.nx;
  s.measurement_weight = Vector::Constant(nx, 100.0);
  s.process_weight = Vector::Constant(nx, 100.0);
  s.theta_prior_weight = Vector::Constant(1, 1.0);
  // The joint PDDP plans from the measured state: its window (single shooting through contacts)
  // predicts the current state 4-49 (norm; the torso 5-20 cm) away from the measurement, and
  // from the prediction its walk fails at every window length and prior weight tried
  // (README: adaptive MPC; the benchmark keeps a row of each).
  s.joint_plan_from_measurement = true;
  s.planner.max_iterations = options.planner_iterations;
  s.planner.threads = options.threads;
  s.planner.gradient_tolerance = 1e-6;
  s.estimator.jacobians = CeresEstimatorOptions::Jacobians::kModel;  // MuJoCo's transition differences
  s.estimator.max_iterations = 50;
  // Jacobians differenced through a contact simulation are good to ~1e-6 relative: a window can
  // stop on its step size at a scaled gradient of 2e-6 (measured), which is its minimum.
  s.estimator.stationarity_tolerance = 1e-5;
  // tangent states: the torso position is p_ref + ξ[0:3], the standing height p_ref,z
  const double goal = c.goal_x;
  s.success = [goal, p_ref](const Matrix& X) {
    const auto x = X.col(X.cols() - 1);
    return std::hypot(p_ref[0] + x[0] - goal, p_ref[1] + x[1]) <= 0.05 && std::abs(x[2]) <= 0.05;
  };
  return s;
}

}  // namespace ocp
