#include "problems/switched_lq.h"

#include <string>

#include "ocp/autodiff.h"
#include "problems/quadratic_costs.h"

namespace ocp::tasks {
namespace {

// Φ = q + ½(x1 - 4)² + ½(x2 - 2)².
struct SwitchedLqTerminal {
  static constexpr int kNx = 3, kNp = 1;
  template <class T>
  T operator()(const T* x, const T*) const {
    const T e1 = x[0] - 4.0, e2 = x[1] - 2.0;
    return x[2] + 0.5 * (e1 * e1 + e2 * e2);
  }
};

}  // namespace

Problem MakeSwitchedLq(const TaskOptions& options) {
  const SwitchedLqConstants c;
  const TimeGrid grid = ResolveTimeGrid(options, c.default_horizon, 1.0);
  if (grid.horizon < 2) throw InvalidProblemError("horizon", "switched_lq needs at least one stage per mode");
  const int first_stages = grid.horizon / 2, second_stages = grid.horizon - first_stages;
  const auto mode1 = MakeDiscretizedDynamics(SwitchedLqMode{0.6, 1.2, -0.8, 3.4, 1.0, 1.0, true}, options.integrator,
                                             1.0 / first_stages);
  const auto mode2 = MakeDiscretizedDynamics(SwitchedLqMode{4.0, 3.0, -1.0, 0.0, 2.0, -1.0, false}, options.integrator,
                                             1.0 / second_stages);
  const auto no_cost = MakeAutoDiffStageCost(ZeroStageCost<3, 1, 1>{});

  ProblemDefinition def;
  def.name = "switched_lq";
  for (int t = 0; t < grid.horizon; ++t) def.stages.push_back({t < first_stages ? mode1 : mode2, no_cost});
  def.terminal_cost = MakeAutoDiffTerminalCost(SwitchedLqTerminal{});
  def.x0 = (Vector(3) << 0.0, 2.0, 0.0).finished();
  def.theta = Vector::Constant(1, c.initial_switch_time);
  def.theta_bounds = Bounds::Box(Vector::Constant(1, 0.01), Vector::Constant(1, 1.99));
  def.time_step = 1.0 / first_stages;  // normalised time per stage of mode 1
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
