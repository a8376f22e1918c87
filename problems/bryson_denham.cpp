#include "problems/bryson_denham.h"

#include "ocp/autodiff.h"

namespace ocp::tasks {
namespace {

struct DoubleIntegrator {
  static constexpr int kNx = 2, kNu = 1, kNp = 0;
  template <class T>
  void operator()(const T* x, const T* u, const T*, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0];
  }
};
struct HalfEffort {
  static constexpr int kNx = 2, kNu = 1, kNp = 0;
  double dt;
  template <class T>
  T operator()(const T*, const T* u, const T*) const {
    return 0.5 * dt * u[0] * u[0];
  }
};
struct NoTerminalCost {
  static constexpr int kNx = 2, kNp = 0;
  template <class T>
  T operator()(const T*, const T*) const {
    return T(0.0);
  }
};
// (x, v)(1) = (0, -1).
struct FinalState {
  static constexpr int kNc = 2, kNx = 2, kNp = 0;
  template <class T>
  void operator()(const T* x, const T*, T* c) const {
    c[0] = x[0];
    c[1] = x[1] + 1.0;
  }
};

}  // namespace

Problem MakeBrysonDenham(const TaskOptions& options) {
  const BrysonDenhamConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, 1.0);
  ProblemDefinition def;
  def.name = "bryson_denham";
  def.state_names = {"position [-]", "velocity [-]"};
  def.control_names = {"acceleration [-]"};
  def.stages = RepeatStage({MakeDiscretizedDynamics(DoubleIntegrator{}, options.integrator, grid.time_step),
                            MakeAutoDiffStageCost(HalfEffort{grid.time_step})},
                           grid.horizon);
  def.terminal_cost = MakeAutoDiffTerminalCost(NoTerminalCost{});
  def.terminal_constraint = MakeAutoDiffTerminalConstraint(FinalState{});
  def.x0 = (Vector(2) << 0.0, 1.0).finished();
  def.theta.resize(0);
  def.state_bounds = Bounds::Box(Vector::Constant(2, -INFINITY), (Vector(2) << c.bound, INFINITY).finished());
  def.time_step = grid.time_step;
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
