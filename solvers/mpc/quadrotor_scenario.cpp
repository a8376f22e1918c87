#include "mpc/quadrotor_scenario.h"

#include <cmath>

#include "ocp/autodiff.h"
#include "problems/quadrotor.h"

namespace ocp {
namespace {

// The quadrotor with θ = (mass) and the nominal geometry and inertias.
struct QuadrotorOfMass {
  static constexpr int kNx = 12, kNu = 4, kNp = 1;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    const tasks::QuadrotorConstants c;
    const T full[5] = {p[0], T(c.arm_length), T(c.Ixx), T(c.Iyy), T(c.Izz)};
    tasks::QuadrotorDynamics{}(x, u, full, xdot);
  }
};
constexpr double kGoal[3] = {1.0, 1.0, 1.0};
// The quadrotor task's costs (quadrotor.h) with f̄ = the believed hover thrust m g / 4 of θ.
struct FlightStage {
  static constexpr int kNx = 12, kNu = 4, kNp = 1;
  double dt;
  template <class T>
  T operator()(const T* x, const T* u, const T* p) const {
    const T hover = p[0] * 9.81 / 4.0;
    T v = T(0.0);
    for (int i = 0; i < 3; ++i) v += (x[i] - kGoal[i]) * (x[i] - kGoal[i]);
    for (int i = 3; i < 12; ++i) v += 0.1 * x[i] * x[i];
    for (int i = 0; i < 4; ++i) v += 0.1 * (u[i] - hover) * (u[i] - hover);
    return 0.5 * dt * v;
  }
};
struct FlightTerminal {
  static constexpr int kNx = 12, kNp = 1;
  template <class T>
  T operator()(const T* x, const T*) const {
    T v = T(0.0);
    for (int i = 0; i < 3; ++i) v += 100.0 * (x[i] - kGoal[i]) * (x[i] - kGoal[i]);
    for (int i = 3; i < 12; ++i) v += 10.0 * x[i] * x[i];
    return 0.5 * v;
  }
};

}  // namespace

AdaptiveMpcScenario MakeQuadrotorAdaptiveScenario(const QuadrotorScenarioOptions& options) {
  const tasks::QuadrotorConstants c;
  const double dt = 0.02;
  AdaptiveMpcScenario s;
  s.name = "quadrotor_adaptive";
  s.model = MakeDiscretizedDynamics(QuadrotorOfMass{}, Integrator::kRK4, dt);
  s.stage_cost = MakeAutoDiffStageCost(FlightStage{dt});
  s.terminal_cost = MakeAutoDiffTerminalCost(FlightTerminal{});
  s.control_bounds = Bounds::Box(Vector::Zero(4), Vector::Constant(4, c.max_thrust));
  s.initial_control = Vector::Constant(4, c.mass * 9.81 / 4.0);  // hover thrust of the believed mass
  s.theta_bounds = Bounds::Box(Vector::Constant(1, 0.1), Vector::Constant(1, 2.0));
  s.theta_true = Vector::Constant(1, 0.7);
  s.theta_initial = Vector::Constant(1, c.mass);
  s.x0 = Vector::Zero(12);
  s.steps = options.steps;
  s.plan_horizon = 50;
  s.estimation_window = 25;
  s.min_window = 5;
  s.time_step = dt;
  s.measurement_noise = options.measurement_noise;
  s.seed = options.seed;
  s.measurement_weight = Vector::Constant(12, 100.0);
  s.process_weight = Vector::Constant(12, 100.0);
  s.theta_prior_weight = Vector::Constant(1, 0.1);
  s.planner.max_iterations = 30;
  s.planner.gradient_tolerance = 1e-6;
  const int last = static_cast<int>(std::round(0.5 / dt));
  s.success = [last](const Matrix& X) {
    for (int t = static_cast<int>(X.cols()) - last; t < X.cols(); ++t) {
      double d2 = 0.0;
      for (int i = 0; i < 3; ++i) d2 += (X(i, t) - kGoal[i]) * (X(i, t) - kGoal[i]);
      if (std::sqrt(d2) > 0.05) return false;
    }
    return true;
  };
  return s;
}

}  // namespace ocp
