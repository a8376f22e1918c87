#include "problems/quadrotor_sto.h"

#include "problems/quadrotor.h"
#include "problems/switched_lq_sto.h"

namespace ocp::tasks {
namespace {

constexpr double kGoal[3] = {1.0, 1.0, 1.0};

struct NominalQuadrotor {
  static constexpr int kNx = 12, kNu = 4, kNp = 0;
  template <class T>
  void operator()(const T* x, const T* u, const T*, T* xdot) const {
    const QuadrotorConstants c;
    const T p[5] = {T(c.mass), T(c.arm_length), T(c.Ixx), T(c.Iyy), T(c.Izz)};
    QuadrotorDynamics{}(x, u, p, xdot);
  }
};
double HoverThrust() {
  const QuadrotorConstants c;
  return c.mass * 9.81 / 4.0;
}
// w + ½ 0.1 Σ(f − f̄)² + ½ 0.1 |ω|².
struct MoveRunning {
  static constexpr int kNx = 12, kNu = 4, kNp = 0;
  template <class T>
  T operator()(const T* x, const T* u, const T*) const {
    const double hover = HoverThrust();
    T sum = T(0.0);
    for (int i = 0; i < 4; ++i) sum += (u[i] - hover) * (u[i] - hover);
    for (int i = 9; i < 12; ++i) sum += x[i] * x[i];
    return 1.0 + 0.05 * sum;
  }
};
// ½[Σ q (x − x̄)² + 0.1 Σ(f − f̄)²], q = (1,1,1, 0.1 × 9), x̄ = hover at the goal.
struct HoverRunning {
  static constexpr int kNx = 12, kNu = 4, kNp = 0;
  template <class T>
  T operator()(const T* x, const T* u, const T*) const {
    const double hover = HoverThrust();
    T sum = T(0.0);
    for (int i = 0; i < 3; ++i) sum += (x[i] - kGoal[i]) * (x[i] - kGoal[i]);
    for (int i = 3; i < 12; ++i) sum += 0.1 * x[i] * x[i];
    for (int i = 0; i < 4; ++i) sum += 0.1 * (u[i] - hover) * (u[i] - hover);
    return 0.5 * sum;
  }
};
// ½ q_p |p − target|² + ½ q_v |v|² (+ ½ q_a (|η|² + |ω|²)).
struct ReachPoint {
  static constexpr int kNx = 12, kNp = 0;
  double target[3], q_p, q_v, q_a;
  template <class T>
  T operator()(const T* x, const T*) const {
    T sum = T(0.0);
    for (int i = 0; i < 3; ++i) sum += q_p * (x[i] - target[i]) * (x[i] - target[i]);
    for (int i = 6; i < 9; ++i) sum += q_v * x[i] * x[i];
    for (int i = 3; i < 6; ++i) sum += q_a * x[i] * x[i];
    for (int i = 9; i < 12; ++i) sum += q_a * x[i] * x[i];
    return 0.5 * sum;
  }
};

}  // namespace

SwitchingTimeDefinition MakeQuadrotorStoDefinition(const TaskOptions& options) {
  const QuadrotorConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, 90, 1.0);
  const std::vector<int> n = SplitStages(grid.horizon, 3);
  SwitchingTimeDefinition d;
  d.name = "quadrotor_sto";
  d.state_names = {"x [m]", "y [m]", "z [m]", "roll [rad]", "pitch [rad]", "yaw [rad]", "v_x [m/s]", "v_y [m/s]", "v_z [m/s]", "roll rate [rad/s]", "pitch rate [rad/s]", "yaw rate [rad/s]"};
  d.control_names = {"thrust 1 [N]", "thrust 2 [N]", "thrust 3 [N]", "thrust 4 [N]"};
  d.modes.push_back(MakeMode<3>("take-off", 0, n[0], NominalQuadrotor{}, MoveRunning{},
                                ReachPoint{{0.0, 0.0, 1.0}, 50.0, 5.0, 0.0}, options.integrator));
  d.modes.push_back(MakeMode<3>("transit", 1, n[1], NominalQuadrotor{}, MoveRunning{},
                                ReachPoint{{kGoal[0], kGoal[1], kGoal[2]}, 50.0, 5.0, 0.0}, options.integrator));
  d.modes.push_back(MakeMode<3>("hover", 2, n[2], NominalQuadrotor{}, HoverRunning{},
                                ReachPoint{{kGoal[0], kGoal[1], kGoal[2]}, 100.0, 10.0, 10.0}, options.integrator));
  d.x0 = Vector::Zero(12);
  d.durations = Vector::Constant(3, 1.0);
  d.physical_parameters.resize(0);
  d.min_duration = 0.05;
  d.total_time_rule = TotalTimeRule::kConstraint;
  d.total_time = 3.0;
  d.control_bounds = Bounds::Box(Vector::Zero(4), Vector::Constant(4, c.max_thrust));
  d.initial_controls = Matrix::Constant(4, grid.horizon, HoverThrust());
  return d;
}

Problem MakeQuadrotorSto(const TaskOptions& options) { return MakeSwitchingTimeProblem(MakeQuadrotorStoDefinition(options)); }

}  // namespace ocp::tasks
