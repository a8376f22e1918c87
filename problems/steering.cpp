#include "problems/steering.h"

#include <cmath>

#include "ocp/autodiff.h"
#include "ocp/free_final_time.h"

namespace ocp::tasks {
namespace {

// In physical time (free_final_time.h scales it by t_f).
struct SteeringDynamics {
  static constexpr int kNx = 4, kNu = 1, kNp = 0;
  double a;
  template <class T>
  void operator()(const T* x, const T* u, const T*, T* xdot) const {
    using std::cos;
    using std::sin;
    xdot[0] = x[2];
    xdot[1] = x[3];
    xdot[2] = a * cos(u[0]);
    xdot[3] = a * sin(u[0]);
  }
};
// x2 = 5, x3 = 45, x4 = 0 at t_f.
struct FinalConditions {
  static constexpr int kNc = 3, kNx = 4, kNp = 0;
  template <class T>
  void operator()(const T* x, const T*, T* c) const {
    c[0] = x[1] - 5.0;
    c[1] = x[2] - 45.0;
    c[2] = x[3];
  }
};

}  // namespace

Problem MakeSteering(const TaskOptions& options) {
  const SteeringConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, 1.0);
  ProblemDefinition def;
  def.name = "steering";
  def.state_names = {"x1 [-]", "x2 [-]", "x3 [-]", "x4 [-]"};
  def.control_names = {"steering angle [rad]"};
  def.parameter_names = {"final time [-]"};
  def.stages = FreeFinalTimeStages(SteeringDynamics{c.acceleration}, options.integrator, grid.horizon);
  def.terminal_cost = MakeAutoDiffTerminalCost(FinalTimeCost<4, 1>{});
  def.terminal_constraint =
      MakeAutoDiffTerminalConstraint(TerminalConstraintOnPhysicalParameters<FinalConditions>{{}});
  def.x0 = Vector::Zero(4);
  def.theta = Vector::Constant(1, 1.0);
  def.theta_bounds = Bounds::Box(Vector::Constant(1, 0.05), Vector::Constant(1, 10.0));
  def.control_bounds = Bounds::Box(Vector::Constant(1, -M_PI / 2), Vector::Constant(1, M_PI / 2));
  def.time_step = grid.time_step;  // normalised time
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
