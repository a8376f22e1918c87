#include "problems/min_time_double_integrator.h"

#include "ocp/autodiff.h"
#include "problems/quadratic_costs.h"

namespace ocp::tasks {
namespace {

// d(p, v)/dτ = t_f (v, u).
struct TimeScaledDoubleIntegrator {
  static constexpr int kNx = 2, kNu = 1, kNp = 1;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    xdot[0] = p[0] * x[1];
    xdot[1] = p[0] * u[0];
  }
};
struct FinalTime {
  static constexpr int kNx = 2, kNp = 1;
  template <class T>
  T operator()(const T*, const T* p) const {
    return p[0];
  }
};
struct AtRestAtTheOrigin {
  static constexpr int kNc = 2, kNx = 2, kNp = 1;
  template <class T>
  void operator()(const T* x, const T*, T* c) const {
    c[0] = x[0];
    c[1] = x[1];
  }
};

}  // namespace

Problem MakeMinTimeDoubleIntegrator(const TaskOptions& options) {
  const MinTimeDoubleIntegratorConstants c;
  const TimeGrid grid = ResolveTimeGrid(options, c.default_horizon, 1.0);  // normalised time
  ProblemDefinition def;
  def.name = "min_time_double_integrator";
  def.stages =
      RepeatStage({MakeDiscretizedDynamics(TimeScaledDoubleIntegrator{}, options.integrator, grid.time_step),
                   MakeAutoDiffStageCost(ZeroStageCost<2, 1, 1>{})},
                  grid.horizon);
  def.terminal_cost = MakeAutoDiffTerminalCost(FinalTime{});
  def.terminal_constraint = MakeAutoDiffTerminalConstraint(AtRestAtTheOrigin{});
  def.x0 = (Vector(2) << c.initial_position, 0.0).finished();
  def.theta = Vector::Constant(1, c.initial_final_time);
  def.theta_bounds = Bounds::Box(Vector::Constant(1, 0.1), Vector::Constant(1, 100.0));
  def.control_bounds = Bounds::Box(Vector::Constant(1, -1.0), Vector::Constant(1, 1.0));
  def.time_step = grid.time_step;  // in normalised time τ; seconds are θ · time_step
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
