#include "problems/cartpole_sto.h"

#include <cmath>

#include "problems/cartpole.h"
#include "problems/switched_lq_sto.h"

namespace ocp::tasks {
namespace {

// The cartpole with its nominal constants (no physical parameters in θ).
struct NominalCartpole {
  static constexpr int kNx = 4, kNu = 1, kNp = 0;
  template <class T>
  void operator()(const T* x, const T* u, const T*, T* xdot) const {
    const CartpoleConstants c;
    const T p[3] = {T(c.cart_mass), T(c.pole_mass), T(c.half_length)};
    CartpoleDynamics{}(x, u, p, xdot);
  }
};
struct SwingUpRunning {
  static constexpr int kNx = 4, kNu = 1, kNp = 0;
  template <class T>
  T operator()(const T*, const T* u, const T*) const {
    return 1.0 + 0.005 * u[0] * u[0];
  }
};
struct BalanceRunning {
  static constexpr int kNx = 4, kNu = 1, kNp = 0;
  template <class T>
  T operator()(const T* x, const T* u, const T*) const {
    return 0.5 * (x[0] * x[0] + x[1] * x[1] + 0.1 * (x[2] * x[2] + x[3] * x[3]) + 0.01 * u[0] * u[0]);
  }
};
// ½[q (a² + ϑ²) + r (ȧ² + ϑ̇²)].
struct NearUpright {
  static constexpr int kNx = 4, kNp = 0;
  double q, r;
  template <class T>
  T operator()(const T* x, const T*) const {
    return 0.5 * (q * (x[0] * x[0] + x[1] * x[1]) + r * (x[2] * x[2] + x[3] * x[3]));
  }
};

}  // namespace

SwitchingTimeDefinition MakeCartpoleStoDefinition(const TaskOptions& options) {
  const CartpoleConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, 80, 1.0);
  const std::vector<int> n = SplitStages(grid.horizon, 2);
  SwitchingTimeDefinition d;
  d.name = "cartpole_sto";
  d.state_names = {"cart position [m]", "pole angle [rad]", "cart velocity [m/s]", "pole rate [rad/s]"};
  d.control_names = {"cart force [N]"};
  d.modes.push_back(MakeMode<2>("swing-up", 0, n[0], NominalCartpole{}, SwingUpRunning{}, NearUpright{50.0, 5.0},
                                options.integrator));
  d.modes.push_back(MakeMode<2>("balance", 1, n[1], NominalCartpole{}, BalanceRunning{}, NearUpright{100.0, 10.0},
                                options.integrator));
  d.x0 = (Vector(4) << 0.0, M_PI, 0.0, 0.0).finished();
  d.durations = (Vector(2) << 2.0, 2.0).finished();
  d.physical_parameters.resize(0);
  d.min_duration = 0.1;
  d.total_time_rule = TotalTimeRule::kConstraint;
  d.total_time = 4.0;
  d.control_bounds = Bounds::Box(Vector::Constant(1, -c.force_limit), Vector::Constant(1, c.force_limit));
  return d;
}

Problem MakeCartpoleSto(const TaskOptions& options) { return MakeSwitchingTimeProblem(MakeCartpoleStoDefinition(options)); }

SwitchingTimeDefinition MakeCartpoleStoStateGuessDefinition(const TaskOptions& options) {
  SwitchingTimeDefinition d = MakeCartpoleStoDefinition(options);
  d.name = "cartpole_sto_state_guess";
  const std::vector<int> starts = ModeStartStages(d);
  d.initial_states = Matrix::Zero(4, starts.back() + 1);
  for (int t = 0; t <= starts[1]; ++t) d.initial_states(1, t) = M_PI * (1.0 - static_cast<double>(t) / starts[1]);
  return d;
}

Problem MakeCartpoleStoStateGuess(const TaskOptions& options) {
  return MakeSwitchingTimeProblem(MakeCartpoleStoStateGuessDefinition(options));
}

}  // namespace ocp::tasks
