#include "problems/hang_glider.h"

#include <cmath>

#include "ocp/autodiff.h"
#include "ocp/free_final_time.h"

namespace ocp::tasks {
namespace {

struct FinalGlide {
  static constexpr int kNc = 3, kNx = 4, kNp = 0;
  double y, vx, vy;
  template <class T>
  void operator()(const T* x, const T*, T* c) const {
    c[0] = x[1] - y;
    c[1] = x[2] - vx;
    c[2] = x[3] - vy;
  }
};

}  // namespace

Problem MakeHangGlider(const TaskOptions& options) {
  const HangGliderConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, 1.0);  // normalised time
  ProblemDefinition def;
  def.name = "hang_glider";
  def.state_names = {"range x [m]", "altitude y [m]", "horizontal speed [m/s]", "vertical speed [m/s]"};
  def.control_names = {"lift coefficient c_L [-]"};
  def.parameter_names = {"final time [s]"};
  // The integrator's step is never coarser than the default grid's, t_f / 100: below it the
  // optimiser, which sets the step through t_f, finds range in the integration error. Measured
  // at T = 50 with one RK4 step per stage (≈ 2 s): Ipopt ran to a "range" of 4228 m (3000
  // iterations, the speed 149 m/s in a final dive), PDDP-AL failed at 2695 m and the SQP's QPs
  // broke down; with two steps per stage all three converge to 1247.24 m (1248.03 continuous).
  // Explicit Euler amplifies the glider's lightly damped oscillation at any step, so it needs a
  // finer one: at T = 100 with 1 and 4 Euler steps per stage Ipopt reported "ranges" of 17 840
  // and 13 230 m and PDDP-AL's first rollout diverged; with 16, both reach 1248.20 (64: 1247.95).
  const int finest = options.integrator == Integrator::kExplicitEuler ? 16 * c.default_horizon : c.default_horizon;
  const int steps = (finest + grid.horizon - 1) / grid.horizon;
  def.stages = FreeFinalTimeStages(HangGliderDynamics{c}, options.integrator, grid.horizon, steps);
  def.terminal_cost = MakeAutoDiffTerminalCost(MaximizeTerminalState<4, 1, 0>{});  // Φ = −x(t_f)
  def.terminal_constraint =
      MakeAutoDiffTerminalConstraint(TerminalConstraintOnPhysicalParameters<FinalGlide>{{c.y_final, c.vx, c.vy}});
  def.x0 = (Vector(4) << 0.0, c.y0, c.vx, c.vy).finished();
  def.theta = Vector::Constant(1, 100.0);
  def.theta_bounds = Bounds::Box(Vector::Constant(1, 1.0), Vector::Constant(1, 1000.0));
  def.control_bounds = Bounds::Box(Vector::Constant(1, 0.0), Vector::Constant(1, c.lift_max));
  def.initial_controls = Matrix::Constant(1, grid.horizon, 1.0);
  def.state_bounds = Bounds::Box((Vector(4) << 0.0, -INFINITY, 0.0, -INFINITY).finished(),
                                 Vector::Constant(4, INFINITY));
  // A straight glide at the end speeds for the solvers whose states are variables (COPS' guess
  // with t_f = 100 s instead of 1).
  const int T = grid.horizon;
  def.initial_states.resize(4, T + 1);
  for (int t = 0; t <= T; ++t) {
    const double tau = static_cast<double>(t) / T;
    def.initial_states.col(t) << c.vx * def.theta[0] * tau, c.y0 + tau * (c.y_final - c.y0), c.vx, c.vy;
  }
  def.time_step = grid.time_step;  // in normalised time τ; seconds are θ · time_step
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
