#include "problems/catalyst_mixing.h"

#include "ocp/autodiff.h"
#include "problems/quadratic_costs.h"

namespace ocp::tasks {
namespace {

struct CatalystReactor {
  static constexpr int kNx = 2, kNu = 1, kNp = 0;
  template <class T>
  void operator()(const T* x, const T* u, const T*, T* xdot) const {
    xdot[0] = u[0] * (10.0 * x[1] - x[0]);
    xdot[1] = u[0] * (x[0] - 10.0 * x[1]) - (1.0 - u[0]) * x[1];
  }
};
// −1 + x1(1) + x2(1): minus the fraction of the feed converted to the product.
struct ProductYield {
  static constexpr int kNx = 2, kNp = 0;
  template <class T>
  T operator()(const T* x, const T*) const {
    return x[0] + x[1] - 1.0;
  }
};

}  // namespace

Problem MakeCatalystMixing(const TaskOptions& options) {
  const CatalystMixingConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, 1.0);
  ProblemDefinition def;
  def.name = "catalyst_mixing";
  def.state_names = {"species A fraction [-]", "species B fraction [-]"};
  def.control_names = {"share of catalyst 1 [-]"};
  def.stages = RepeatStage({MakeDiscretizedDynamics(CatalystReactor{}, options.integrator, grid.time_step),
                            MakeAutoDiffStageCost(ZeroStageCost<2, 1, 0>{})},
                           grid.horizon);
  def.terminal_cost = MakeAutoDiffTerminalCost(ProductYield{});
  def.x0 = (Vector(2) << 1.0, 0.0).finished();
  def.theta.resize(0);
  def.control_bounds = Bounds::Box(Vector::Zero(1), Vector::Ones(1));
  def.time_step = grid.time_step;
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
