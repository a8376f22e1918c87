#include "problems/hanging_chain.h"

#include <cmath>

#include "ocp/autodiff.h"

namespace ocp::tasks {
namespace {

// (x, s, E)' = (u, √(1 + u²), x √(1 + u²)).
struct ChainProfile {
  static constexpr int kNx = 3, kNu = 1, kNp = 0;
  template <class T>
  void operator()(const T* x, const T* u, const T*, T* xdot) const {
    using std::sqrt;
    const T arc = sqrt(1.0 + u[0] * u[0]);
    xdot[0] = u[0];
    xdot[1] = arc;
    xdot[2] = x[0] * arc;
  }
};
struct NoStageCost {
  static constexpr int kNx = 3, kNu = 1, kNp = 0;
  template <class T>
  T operator()(const T*, const T*, const T*) const {
    return T(0.0);
  }
};
struct Energy {
  static constexpr int kNx = 3, kNp = 0;
  template <class T>
  T operator()(const T* x, const T*) const {
    return x[2];
  }
};
// (x, s)(1) = (b, L).
struct EndHeightAndLength {
  static constexpr int kNc = 2, kNx = 3, kNp = 0;
  double b, length;
  template <class T>
  void operator()(const T* x, const T*, T* c) const {
    c[0] = x[0] - b;
    c[1] = x[1] - length;
  }
};

}  // namespace

Problem MakeHangingChain(const TaskOptions& options) {
  const HangingChainConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, 1.0);
  ProblemDefinition def;
  def.name = "hanging_chain";
  def.state_names = {"height [-]", "arc length [-]", "potential energy [-]"};
  def.control_names = {"slope [-]"};
  def.stages = RepeatStage({MakeDiscretizedDynamics(ChainProfile{}, options.integrator, grid.time_step),
                            MakeAutoDiffStageCost(NoStageCost{})},
                           grid.horizon);
  def.terminal_cost = MakeAutoDiffTerminalCost(Energy{});
  def.terminal_constraint = MakeAutoDiffTerminalConstraint(EndHeightAndLength{c.b, c.length});
  def.x0 = (Vector(3) << c.a, 0.0, 0.0).finished();
  def.theta.resize(0);
  def.initial_controls.resize(1, grid.horizon);
  for (int t = 0; t < grid.horizon; ++t)
    def.initial_controls(0, t) = 4.0 * std::abs(c.b - c.a) * ((t + 0.5) * grid.time_step - 0.25);
  def.time_step = grid.time_step;
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
