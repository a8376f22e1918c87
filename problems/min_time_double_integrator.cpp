#include "problems/min_time_double_integrator.h"

#include "ocp/autodiff.h"
#include "ocp/free_final_time.h"

namespace ocp::tasks {
namespace {

// (ṗ, v̇) = (v, u) in physical time (free_final_time.h scales it by t_f).
struct DoubleIntegrator {
  static constexpr int kNx = 2, kNu = 1, kNp = 0;
  template <class T>
  void operator()(const T* x, const T* u, const T*, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0];
  }
};
struct AtRestAtTheOrigin {
  static constexpr int kNc = 2, kNx = 2, kNp = 0;
  template <class T>
  void operator()(const T* x, const T*, T* c) const {
    c[0] = x[0];
    c[1] = x[1];
  }
};

}  // namespace

Problem MakeMinTimeDoubleIntegrator(const TaskOptions& options) {
  const MinTimeDoubleIntegratorConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, 1.0);  // normalised time
  ProblemDefinition def;
  def.name = "min_time_double_integrator";
  def.state_names = {"position [m]", "velocity [m/s]"};
  def.control_names = {"acceleration [m/s^2]"};
  def.parameter_names = {"final time [s]"};
  def.stages = FreeFinalTimeStages(DoubleIntegrator{}, options.integrator, grid.horizon);
  def.terminal_cost = MakeAutoDiffTerminalCost(FinalTimeCost<2, 1>{});
  def.terminal_constraint =
      MakeAutoDiffTerminalConstraint(TerminalConstraintOnPhysicalParameters<AtRestAtTheOrigin>{{}});
  def.x0 = (Vector(2) << c.initial_position, 0.0).finished();
  def.theta = Vector::Constant(1, c.initial_final_time);
  def.theta_bounds = Bounds::Box(Vector::Constant(1, 0.1), Vector::Constant(1, 100.0));
  def.control_bounds = Bounds::Box(Vector::Constant(1, -1.0), Vector::Constant(1, 1.0));
  def.time_step = grid.time_step;  // in normalised time τ; seconds are θ · time_step
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
