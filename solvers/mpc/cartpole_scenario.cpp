#include "mpc/cartpole_scenario.h"

#include <cmath>

#include "ocp/autodiff.h"
#include "problems/cartpole.h"
#include "problems/quadratic_costs.h"

namespace ocp {
namespace {

// The cart-pole with a constant external force f = p[3] on the cart: the cart sees u + f.
struct CartpoleInWindDynamics {
  static constexpr int kNx = 4, kNu = 1, kNp = 4;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    const T pushed = u[0] + p[3];
    tasks::CartpoleDynamics{}(x, &pushed, p, xdot);
  }
};

// The task's costs (ℓ, Φ on x and u only) for a θ of np components.
template <int kNp>
void SetCartpoleCosts(double dt, AdaptiveMpcScenario& s) {
  tasks::DiagonalQuadraticStageCost<4, 1, kNp> stage;
  stage.q = {1.0, 1.0, 0.1, 0.1};
  stage.r = {0.01};
  stage.dt = dt;
  tasks::DiagonalQuadraticTerminalCost<4, kNp> terminal;
  terminal.q = {100.0, 100.0, 10.0, 10.0};
  s.stage_cost = MakeAutoDiffStageCost(stage);
  s.terminal_cost = MakeAutoDiffTerminalCost(terminal);
}

}  // namespace

AdaptiveMpcScenario MakeCartpoleAdaptiveScenario(const CartpoleScenarioOptions& options) {
  const tasks::CartpoleConstants c;
  const double dt = 0.05;
  const bool wind = options.wind_force != 0.0;
  AdaptiveMpcScenario s;
  s.name = "cartpole_adaptive";
  if (wind) {
    s.model = MakeDiscretizedDynamics(CartpoleInWindDynamics{}, Integrator::kRK4, dt);
    SetCartpoleCosts<4>(dt, s);
  } else {
    s.model = MakeDiscretizedDynamics(tasks::CartpoleDynamics{}, Integrator::kRK4, dt);
    SetCartpoleCosts<3>(dt, s);
  }
  s.control_bounds = Bounds::Box(Vector::Constant(1, -c.force_limit), Vector::Constant(1, c.force_limit));
  if (wind) {  // the pole's payload is known here: the disturbance alone is what the model misses
    s.theta_bounds = Bounds::Box((Vector(4) << 0.1, 0.01, 0.05, -5.0).finished(), (Vector(4) << 10.0, 5.0, 2.0, 5.0).finished());
    s.theta_true = (Vector(4) << 1.0, 0.4, 0.8, options.wind_force).finished();
    s.theta_initial = (Vector(4) << 1.0, 0.4, 0.8, 0.0).finished();
  } else {
    s.theta_bounds = Bounds::Box((Vector(3) << 0.1, 0.01, 0.05).finished(), (Vector(3) << 10.0, 5.0, 2.0).finished());
    s.theta_true = (Vector(3) << 1.0, 0.4, 0.8).finished();
    s.theta_initial = (Vector(3) << c.cart_mass, c.pole_mass, c.half_length).finished();
  }
  s.x0 = (Vector(4) << 0.0, M_PI, 0.0, 0.0).finished();
  s.steps = options.steps;
  s.plan_horizon = 40;
  s.estimation_window = 20;
  s.min_window = 5;
  s.time_step = dt;
  s.measurement_noise = options.measurement_noise;
  s.process_noise = options.process_noise;
  s.seed = options.seed;
  s.measurement_weight = Vector::Constant(4, 100.0);
  s.process_weight = Vector::Constant(4, 100.0);
  s.theta_prior_weight = Vector::Constant(wind ? 4 : 3, 0.1);
  if (options.payload_drop) {
    s.change_step = options.steps / 2;
    s.theta_after = (Vector(3) << 1.0, 0.1, 0.8).finished();
  }
  s.planner.max_iterations = 50;
  s.planner.gradient_tolerance = 1e-6;
  const int last_second = static_cast<int>(std::round(1.0 / dt));
  const double position_tolerance = wind ? 0.1 : 0.5;
  s.success = [last_second, position_tolerance](const Matrix& X) {
    for (int t = static_cast<int>(X.cols()) - last_second; t < X.cols(); ++t) {
      const double angle = std::remainder(X(1, t), 2.0 * M_PI);
      if (std::abs(angle) >= 0.2 || std::abs(X(0, t)) >= position_tolerance) return false;
    }
    return true;
  };
  return s;
}

}  // namespace ocp
