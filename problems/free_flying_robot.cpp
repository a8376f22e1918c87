#include "problems/free_flying_robot.h"

#include <cmath>

#include "ocp/autodiff.h"

namespace ocp::tasks {
namespace {

// x = (x, y, θ, v_x, v_y, ω), u = (u1, u2, u3, u4).
struct RobotDynamics {
  static constexpr int kNx = 6, kNu = 4, kNp = 0;
  double alpha, beta;
  template <class T>
  void operator()(const T* x, const T* u, const T*, T* xdot) const {
    using std::cos;
    using std::sin;
    const T f1 = u[0] - u[1], f2 = u[2] - u[3];
    xdot[0] = x[3];
    xdot[1] = x[4];
    xdot[2] = x[5];
    xdot[3] = (f1 + f2) * cos(x[2]);
    xdot[4] = (f1 + f2) * sin(x[2]);
    xdot[5] = alpha * f1 - beta * f2;
  }
};
struct Fuel {
  static constexpr int kNx = 6, kNu = 4, kNp = 0;
  static constexpr bool kConstantHessian = true;  // linear in u
  double dt;
  template <class T>
  T operator()(const T*, const T* u, const T*) const {
    return dt * (u[0] + u[1] + u[2] + u[3]);
  }
};
// Each pair of opposed thrusters shares one unit of thrust.
struct ThrusterPairs {
  static constexpr int kNc = 2, kNx = 6, kNu = 4, kNp = 0;
  template <class T>
  void operator()(const T*, const T* u, const T*, T* g) const {
    g[0] = u[0] + u[1] - 1.0;
    g[1] = u[2] + u[3] - 1.0;
  }
};
struct NoTerminalCost {
  static constexpr int kNx = 6, kNp = 0;
  static constexpr bool kConstantHessian = true;
  template <class T>
  T operator()(const T*, const T*) const {
    return T(0.0);
  }
};
struct AtRestAtTheOrigin {
  static constexpr int kNc = 6, kNx = 6, kNp = 0;
  template <class T>
  void operator()(const T* x, const T*, T* c) const {
    for (int i = 0; i < 6; ++i) c[i] = x[i];
  }
};

}  // namespace

Problem MakeFreeFlyingRobot(const TaskOptions& options) {
  const FreeFlyingRobotConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, c.final_time);
  ProblemDefinition def;
  def.name = "free_flying_robot";
  def.state_names = {"x [-]", "y [-]", "heading [rad]", "v_x [-]", "v_y [-]", "turn rate [rad/-]"};
  def.control_names = {"u1 [-]", "u2 [-]", "u3 [-]", "u4 [-]"};
  def.stages = RepeatStage({MakeDiscretizedDynamics(RobotDynamics{c.alpha, c.beta}, options.integrator, grid.time_step),
                            MakeAutoDiffStageCost(Fuel{grid.time_step}), MakeAutoDiffPathConstraint(ThrusterPairs{})},
                           grid.horizon);
  def.terminal_cost = MakeAutoDiffTerminalCost(NoTerminalCost{});
  def.terminal_constraint = MakeAutoDiffTerminalConstraint(AtRestAtTheOrigin{});
  def.x0 = (Vector(6) << -10.0, -10.0, M_PI / 2.0, 0.0, 0.0, 0.0).finished();
  def.theta.resize(0);
  def.control_bounds = Bounds::Box(Vector::Zero(4), Vector::Ones(4));
  def.time_step = grid.time_step;
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
