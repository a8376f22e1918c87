#include "problems/estimation_windows.h"

#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "ocp/autodiff.h"
#include "problems/alpha_pinene.h"
#include "problems/cartpole.h"
#include "problems/pendulum.h"

namespace ocp::tasks {
namespace {

// Simulates x_{t+1} = F(x_t, u_t; θ_true) and measures every state with Gaussian noise.
void FillWindow(EstimationWindow& w, const Vector& x0, const Vector& theta_true, double noise, unsigned seed) {
  const int H = static_cast<int>(w.dynamics.size()), nx = static_cast<int>(x0.size());
  Matrix X(nx, H + 1);
  X.col(0) = x0;
  for (int t = 0; t < H; ++t) w.dynamics[t]->Evaluate(X.col(t), w.controls.col(t), theta_true, X.col(t + 1));
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  w.measurements = X + noise * Matrix::NullaryExpr(nx, H + 1, [&] { return gauss(rng); });
  w.measurement_weight = Vector::Constant(nx, 10.0);
  w.process_weight = Vector::Constant(nx, 100.0);
  w.arrival_state = w.measurements.col(0);
  w.arrival_weight = Vector::Zero(nx);
  w.theta_prior = Vector::Zero(theta_true.size());
  w.theta_prior_weight = Vector::Zero(theta_true.size());
  w.x0_guess = w.measurements.col(0) + Vector::Constant(nx, 0.05);
  w.start_from_measurements = true;
}

int WindowLength(int requested, int default_length) {
  if (requested < 0) throw InvalidProblemError("horizon", "the window length H must be >= 0 (0: the default)");
  return requested == 0 ? default_length : requested;
}

// What distinguishes one synthetic window from another (see the header for the values).
struct SyntheticWindow {
  std::string name;
  int default_length = 0;
  double time_step = 0.0;
  std::function<double(int)> force;  // the known single input u_t
  Vector x0, theta_true, theta_guess;
  Bounds theta_bounds;
  unsigned seed = 0;
};

template <class ContinuousModel>
EstimationWindow Make(const SyntheticWindow& spec, ContinuousModel model, const EstimationWindowOptions& options) {
  const int H = WindowLength(options.horizon, spec.default_length);
  EstimationWindow w;
  w.name = spec.name;
  w.dynamics.assign(H, MakeDiscretizedDynamics(model, options.integrator, spec.time_step));
  w.time_step = spec.time_step;
  w.controls.resize(1, H);
  for (int t = 0; t < H; ++t) w.controls(0, t) = spec.force(t);
  FillWindow(w, spec.x0, spec.theta_true, options.noise, options.seed ? options.seed : spec.seed);
  w.theta_bounds = spec.theta_bounds;
  w.theta_guess = spec.theta_guess;
  return w;
}

}  // namespace

EstimationWindow MakePendulumWindow(const EstimationWindowOptions& options) {
  SyntheticWindow spec;
  spec.name = "pendulum_window";
  spec.default_length = 50;
  spec.time_step = 0.05;
  spec.force = [](int t) { return 2.0 * std::sin(0.3 * t) + std::cos(0.7 * t); };
  spec.x0 = (Vector(2) << 0.4, -0.2).finished();
  spec.theta_true = (Vector(3) << 1.0, 1.0, 0.1).finished();
  spec.theta_bounds = Bounds::Box((Vector(3) << 0.1, 0.2, 0.0).finished(), (Vector(3) << 10.0, 5.0, 2.0).finished());
  spec.theta_guess = (Vector(3) << 1.3, 0.8, 0.3).finished();
  spec.seed = 7;
  return Make(spec, PendulumDynamics{}, options);
}

EstimationWindow MakeCartpoleWindow(const EstimationWindowOptions& options) {
  SyntheticWindow spec;
  spec.name = "cartpole_window";
  spec.default_length = 100;
  spec.time_step = 0.02;
  spec.force = [](int t) { return 4.0 * std::sin(0.2 * t) + 2.0 * std::cos(0.53 * t); };
  spec.x0 = (Vector(4) << 0.0, 0.4, 0.0, 0.0).finished();
  spec.theta_true = (Vector(3) << 1.0, 0.1, 0.5).finished();
  spec.theta_bounds = Bounds::Box((Vector(3) << 0.1, 0.01, 0.05).finished(), (Vector(3) << 10.0, 5.0, 2.0).finished());
  spec.theta_guess = (Vector(3) << 1.3, 0.15, 0.4).finished();
  spec.seed = 11;
  return Make(spec, CartpoleDynamics{}, options);
}

Problem MakePendulumWindowTask(const TaskOptions& options) {
  EstimationWindowOptions o;
  o.horizon = options.horizon;
  o.integrator = options.integrator;
  return LeastSquaresForm(MakePendulumWindow(o)).ShootingProblem();
}

Problem MakeCartpoleWindowTask(const TaskOptions& options) {
  EstimationWindowOptions o;
  o.horizon = options.horizon;
  o.integrator = options.integrator;
  return LeastSquaresForm(MakeCartpoleWindow(o)).ShootingProblem();
}

Problem MakeAlphaPineneTask(const TaskOptions& options) {
  if (options.horizon < 0) throw InvalidProblemError("horizon", "must be >= 0 (0: the task's default)");
  return LeastSquaresForm(MakeAlphaPineneWindow("", options.horizon, options.integrator)).ShootingProblem();
}

}  // namespace ocp::tasks
