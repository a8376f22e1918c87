#include "problems/estimation_windows.h"

#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "ocp/autodiff.h"
#include "problems/alpha_pinene.h"
#include "problems/gas_oil.h"
#include "problems/marine.h"
#include "problems/methanol.h"
#include "problems/cartpole.h"
#include "problems/data_file.h"
#include "problems/pendulum.h"
#include "problems/quadrotor.h"

#ifndef OCPBENCH_DATA_DIR
#define OCPBENCH_DATA_DIR "data"
#endif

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
  std::function<Vector(int)> input;  // the known input u_t
  Vector x0, theta_true, theta_guess;
  Bounds theta_bounds;
  Vector theta_prior, theta_prior_weight;  // empty: no prior
  unsigned seed = 0;
};

template <class ContinuousModel>
EstimationWindow Make(const SyntheticWindow& spec, ContinuousModel model, const EstimationWindowOptions& options) {
  const int H = WindowLength(options.horizon, spec.default_length);
  EstimationWindow w;
  w.name = spec.name;
  w.dynamics.assign(H, MakeDiscretizedDynamics(model, options.integrator, spec.time_step));
  w.time_step = spec.time_step;
  w.controls.resize(ContinuousModel::kNu, H);
  for (int t = 0; t < H; ++t) w.controls.col(t) = spec.input(t);
  FillWindow(w, spec.x0, spec.theta_true, options.noise, options.seed ? options.seed : spec.seed);
  w.theta_bounds = spec.theta_bounds;
  w.theta_guess = spec.theta_guess;
  if (spec.theta_prior.size()) {
    w.theta_prior = spec.theta_prior;
    w.theta_prior_weight = spec.theta_prior_weight;
  }
  return w;
}

}  // namespace

EstimationWindow MakePendulumWindow(const EstimationWindowOptions& options) {
  SyntheticWindow spec;
  spec.name = "pendulum_window";
  spec.default_length = 50;
  spec.time_step = 0.05;
  spec.input = [](int t) { return Vector::Constant(1, 2.0 * std::sin(0.3 * t) + std::cos(0.7 * t)); };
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
  spec.input = [](int t) { return Vector::Constant(1, 4.0 * std::sin(0.2 * t) + 2.0 * std::cos(0.53 * t)); };
  spec.x0 = (Vector(4) << 0.0, 0.4, 0.0, 0.0).finished();
  spec.theta_true = (Vector(3) << 1.0, 0.1, 0.5).finished();
  spec.theta_bounds = Bounds::Box((Vector(3) << 0.1, 0.01, 0.05).finished(), (Vector(3) << 10.0, 5.0, 2.0).finished());
  spec.theta_guess = (Vector(3) << 1.3, 0.15, 0.4).finished();
  spec.seed = 11;
  return Make(spec, CartpoleDynamics{}, options);
}

EstimationWindow MakeQuadrotorWindow(const EstimationWindowOptions& options) {
  const QuadrotorConstants nominal;
  SyntheticWindow spec;
  spec.name = "quadrotor_window";
  spec.default_length = 100;
  spec.time_step = 0.02;
  spec.theta_true = (Vector(5) << 0.6, nominal.arm_length, 5.5e-3, 5.2e-3, 9.5e-3).finished();
  // Collective thrust about the true hover thrust, roll/pitch/yaw differentials as cosines (the
  // rates are then sines and the angles stay within ~0.7 rad over 200 stages).
  const double hover = spec.theta_true[0] * QuadrotorDynamics{}.gravity;
  spec.input = [hover](int t) {
    const double s = 0.02 * t;
    const double collective = hover * (1.0 + 0.1 * std::sin(1.7 * s));
    const double roll = 0.02 * std::cos(3.0 * s), pitch = 0.02 * std::cos(2.3 * s), yaw = 0.1 * std::cos(1.1 * s);
    Vector f(4);  // τ = (l (f4 − f2), l (f3 − f1), k_τ (f1 − f2 + f3 − f4)) = (l roll, l pitch, k_τ yaw)
    f << collective / 4 - pitch / 2 + yaw / 4, collective / 4 - roll / 2 - yaw / 4,
        collective / 4 + pitch / 2 + yaw / 4, collective / 4 + roll / 2 - yaw / 4;
    return f;
  };
  spec.x0 = Vector::Zero(12);
  spec.x0[2] = 1.0;
  spec.theta_guess = (Vector(5) << nominal.mass, nominal.arm_length, nominal.Ixx, nominal.Iyy, nominal.Izz).finished();
  // Thrust differentials fix only l/Ixx and l/Iyy: the arm length is known from a ruler (σ = 1 mm).
  spec.theta_prior = spec.theta_guess;
  spec.theta_prior_weight = (Vector(5) << 0.0, 1e3, 0.0, 0.0, 0.0).finished();
  spec.theta_bounds = Bounds::Box((Vector(5) << 0.1, 0.05, 1e-4, 1e-4, 1e-4).finished(),
                                  (Vector(5) << 5.0, 1.0, 0.1, 0.1, 0.1).finished());
  spec.seed = 13;
  return Make(spec, QuadrotorDynamics{}, options);
}

EstimationWindow MakeCartpoleClosedLoopWindow(int horizon, Integrator integrator, const std::string& csv_path) {
  const std::string path =
      csv_path.empty() ? std::string(OCPBENCH_DATA_DIR) + "/cartpole_closed_loop.csv" : csv_path;
  std::vector<double> u;
  std::vector<Vector> y;
  for (const DataRow& row : ReadDataRows(path, "closed-loop data")) {  // step,u,y0..y3,x0..x3
    const std::string where = path + ":" + std::to_string(row.line);
    if (row.fields.size() != 10) throw std::runtime_error(where + ": expected 10 fields");
    if (NumberField(row, 0, path) != static_cast<double>(y.size()))
      throw std::runtime_error(where + ": steps must count up from 0");
    if (!row.fields[1].empty()) u.push_back(NumberField(row, 1, path));
    Vector yk(4);
    for (int i = 0; i < 4; ++i) yk[i] = NumberField(row, 2 + i, path);
    y.push_back(yk);
  }
  const int steps = static_cast<int>(u.size());
  if (steps < 1 || static_cast<int>(y.size()) != steps + 1)
    throw std::runtime_error(path + ": expected a control on every row but the last");
  const int H = WindowLength(horizon, 50);
  if (H > steps)
    throw InvalidProblemError("horizon", "the closed-loop run has " + std::to_string(steps) + " steps, asked for " +
                                             std::to_string(H));
  EstimationWindow w;
  w.name = "cartpole_mpc_window";
  w.time_step = 0.05;
  w.dynamics.assign(H, MakeDiscretizedDynamics(CartpoleDynamics{}, integrator, w.time_step));
  w.controls.resize(1, H);
  w.measurements.resize(4, H + 1);
  for (int j = 0; j <= H; ++j) {
    const int k = steps - H + j;
    w.measurements.col(j) = y[k];
    if (j < H) w.controls(0, j) = u[k];
  }
  w.measurement_weight = Vector::Constant(4, 100.0);  // the scenario's MHE weights
  w.process_weight = Vector::Constant(4, 100.0);
  w.arrival_state = w.measurements.col(0);
  w.arrival_weight = Vector::Zero(4);
  const CartpoleConstants belief;  // the controllers' initial θ, with the scenario's prior weight
  w.theta_guess = (Vector(3) << belief.cart_mass, belief.pole_mass, belief.half_length).finished();
  w.theta_prior = w.theta_guess;
  w.theta_prior_weight = Vector::Constant(3, 0.1);
  w.theta_bounds = Bounds::Box((Vector(3) << 0.1, 0.01, 0.05).finished(), (Vector(3) << 10.0, 5.0, 2.0).finished());
  w.x0_guess = w.measurements.col(0);
  w.start_from_measurements = true;
  return w;
}

namespace {
Problem WindowTask(EstimationWindow (*make)(const EstimationWindowOptions&), const TaskOptions& options) {
  EstimationWindowOptions o;
  o.horizon = options.horizon;
  o.integrator = options.integrator;
  return LeastSquaresForm(make(o)).ShootingProblem();
}
}  // namespace

Problem MakePendulumWindowTask(const TaskOptions& options) { return WindowTask(MakePendulumWindow, options); }
Problem MakeCartpoleWindowTask(const TaskOptions& options) { return WindowTask(MakeCartpoleWindow, options); }
Problem MakeQuadrotorWindowTask(const TaskOptions& options) { return WindowTask(MakeQuadrotorWindow, options); }

Problem MakeCartpoleClosedLoopWindowTask(const TaskOptions& options) {
  return LeastSquaresForm(MakeCartpoleClosedLoopWindow(options.horizon, options.integrator)).ShootingProblem();
}

namespace {
// A COPS data fit as a task: the horizon is a total stage count (0: the fit's own grid).
Problem DataFitTask(EstimationWindow (*make)(const std::string&, int, Integrator), const TaskOptions& options) {
  if (options.horizon < 0) throw InvalidProblemError("horizon", "must be >= 0 (0: the task's default)");
  return LeastSquaresForm(make("", options.horizon, options.integrator)).ShootingProblem();
}
}  // namespace

Problem MakeAlphaPineneTask(const TaskOptions& options) { return DataFitTask(MakeAlphaPineneWindow, options); }
Problem MakeGasOilTask(const TaskOptions& options) { return DataFitTask(MakeGasOilWindow, options); }
Problem MakeMethanolTask(const TaskOptions& options) { return DataFitTask(MakeMethanolWindow, options); }
Problem MakeMarineTask(const TaskOptions& options) { return DataFitTask(MakeMarineWindow, options); }

}  // namespace ocp::tasks
