#include "problems/switched_lq.h"

#include <string>

#include "ocp/autodiff.h"
#include "ocp/running_cost.h"

namespace ocp::tasks {
namespace {

// Φ = ½(x1 - 4)² + ½(x2 - 2)².
struct SwitchedLqTerminal {
  static constexpr int kNx = 2, kNp = 1;
  template <class T>
  T operator()(const T* x, const T*) const {
    const T e1 = x[0] - 4.0, e2 = x[1] - 2.0;
    return 0.5 * (e1 * e1 + e2 * e2);
  }
};

}  // namespace

Problem MakeSwitchedLq(const TaskOptions& options) {
  const SwitchedLqConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, 1.0);
  if (grid.horizon < 2) throw InvalidProblemError("horizon", "switched_lq needs at least one stage per mode");
  const int first_stages = grid.horizon / 2, second_stages = grid.horizon - first_stages;
  const SwitchedLqMode first_mode{0.6, 1.2, -0.8, 3.4, 1.0, 1.0, true};
  const SwitchedLqMode second_mode{4.0, 3.0, -1.0, 0.0, 2.0, -1.0, false};
  const double dtau1 = 1.0 / first_stages, dtau2 = 1.0 / second_stages;
  const auto mode1 = MakeDiscretizedDynamics(first_mode, options.integrator, dtau1);
  const auto mode2 = MakeDiscretizedDynamics(second_mode, options.integrator, dtau2);
  const auto cost1 = MakeIntegratedRunningCost(first_mode, SwitchedLqRunning{first_mode}, options.integrator, dtau1);
  const auto cost2 =
      MakeIntegratedRunningCost(second_mode, SwitchedLqRunning{second_mode}, options.integrator, dtau2);

  ProblemDefinition def;
  def.name = "switched_lq";
  def.state_names = {"x1 [-]", "x2 [-]"};
  def.control_names = {"u [-]"};
  def.parameter_names = {"switch time t1 [-]"};
  for (int t = 0; t < grid.horizon; ++t) def.stages.push_back(t < first_stages ? Stage{mode1, cost1} : Stage{mode2, cost2});
  def.terminal_cost = MakeAutoDiffTerminalCost(SwitchedLqTerminal{});
  def.x0 = (Vector(2) << 0.0, 2.0).finished();
  def.theta = Vector::Constant(1, c.initial_switch_time);
  def.theta_bounds = Bounds::Box(Vector::Constant(1, 0.01), Vector::Constant(1, 1.99));
  def.time_step = 1.0 / first_stages;  // normalised time per stage of mode 1
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
