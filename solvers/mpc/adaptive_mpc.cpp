#include "adaptive_mpc.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "mpc/joint_problem_models.h"
#include "mpc/moving_horizon_estimator.h"
#include "mpc/theta_arrival.h"
#include "ocp/least_squares_form.h"
#include "ocp/timing.h"

namespace ocp {
namespace {

// The q-quantile (nearest rank) of v; 0 for an empty v.
double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(std::ceil(q * v.size())) - (q > 0.0 ? 1 : 0))];
}

void Check(const AdaptiveMpcScenario& s) {
  auto require = [](bool ok, const std::string& field, const std::string& why) {
    if (!ok) throw InvalidProblemError(field, why);
  };
  require(s.model && s.stage_cost && s.terminal_cost, "model", "model and costs are required");
  const int nx = s.model->nx(), np = s.model->np();
  require(s.theta_true.size() == np && s.theta_initial.size() == np, "theta_true", "size np");
  require(s.x0.size() == nx, "x0", "size nx");
  require(s.steps >= 1 && s.plan_horizon >= 1, "steps", "steps and plan_horizon must be >= 1");
  require(s.estimation_window >= 1 && s.min_window >= 1, "estimation_window", "must be >= 1");
  require(s.measurement_weight.size() == nx && s.process_weight.size() == nx, "measurement_weight", "size nx");
  require(s.theta_prior_weight.size() == np, "theta_prior_weight", "size np");
  require(s.theta_forgetting > 0.0 && s.theta_forgetting <= 1.0, "theta_forgetting", "must lie in (0, 1]");
  require(s.change_detection_ratio > 1.0, "change_detection_ratio", "must be > 1");
  require(s.change_step < 0 || s.theta_after.size() == np, "theta_after", "size np when change_step is set");
  require(static_cast<bool>(s.success), "success", "a success test is required");
}

// The scenario's control guess within its bounds (zero where it gives none).
Vector ControlGuess(const AdaptiveMpcScenario& s) {
  const int nu = s.model->nu();
  Vector guess = s.initial_control.size() == nu ? s.initial_control : Vector(Vector::Zero(nu));
  if (s.control_bounds.size()) guess = guess.cwiseMax(s.control_bounds.lower).cwiseMin(s.control_bounds.upper);
  return guess;
}

// The run's end, the same in closed and open loop: the terminal cost (on the plant's final θ) and
// the last trace entry at x_T, the success test, and the final estimate's error.
void FinishRun(const AdaptiveMpcScenario& s, const Matrix& X, const Matrix& Y, const Vector& theta_estimate,
               const Vector& theta_plant, ClosedLoopResult& result) {
  result.cost += s.terminal_cost->Evaluate(X.col(s.steps), Vector(), theta_plant);
  result.trace.push_back({s.steps, s.steps * s.time_step, X.col(s.steps), Y.col(s.steps),
                          Vector::Zero(s.model->nu()), theta_estimate, 0.0, 0.0, ""});
  result.success = s.success(X);
  result.final_theta_error = (theta_estimate - theta_plant).lpNorm<Eigen::Infinity>() /
                             std::max(1e-12, theta_plant.lpNorm<Eigen::Infinity>());
}

}  // namespace

std::string ControllerName(AdaptiveController c) {
  switch (c) {
    case AdaptiveController::kFixedWrong: return "ddp-wrong-theta";
    case AdaptiveController::kTwoStage: return "ceres-mhe+ddp";
    case AdaptiveController::kJoint: return "pddp-joint";
    case AdaptiveController::kOracle: return "ddp-oracle";
  }
  return "unknown";
}

ClosedLoopResult RunClosedLoop(const AdaptiveMpcScenario& s, AdaptiveController controller) {
  Check(s);
  const int nx = s.model->nx(), nu = s.model->nu(), np = s.model->np(), N = s.plan_horizon;
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto noise = [&](double sigma) { return Vector(Vector::NullaryExpr(nx, [&] { return sigma * gauss(rng); })); };

  ClosedLoopResult result;
  result.scenario = s.name;
  result.controller = ControllerName(controller);
  Vector theta_plant = s.theta_true;
  Vector theta_hat = controller == AdaptiveController::kOracle ? s.theta_true : s.theta_initial;
  Matrix X(nx, s.steps + 1), Y(nx, s.steps + 1), U_applied(nu, s.steps);
  X.col(0) = s.x0;
  Y.col(0) = s.x0 + noise(s.measurement_noise);
  // Warm start: the previous plan, shifted; at the start and after a failed plan, the guess.
  const Matrix cold_plan = ControlGuess(s).replicate(1, N);
  Matrix plan = cold_plan;
  std::vector<double> solve_ms, estimation_ms;
  Vector estimated_window_start = s.x0;
  bool have_window_start = false;  // the joint estimator's last estimate of its window's first state
  Vector previous_start = s.x0;    // where the last plan started (for predicting a lost measurement)
  ThetaArrivalOptions arrival_options;
  arrival_options.carry = s.carry_theta_information;
  arrival_options.forgetting = s.theta_forgetting;
  arrival_options.change_detection_ratio = s.change_detection_ratio;
  ThetaArrival arrival(arrival_options, np, s.estimation_window);  // the joint PDDP's
  std::unique_ptr<MovingHorizonEstimator> mhe;                     // the two-stage controller's
  if (controller == AdaptiveController::kTwoStage) {
    MovingHorizonEstimatorOptions o;
    o.window = s.estimation_window;
    o.min_window = std::min(s.min_window, s.estimation_window);
    o.measurement_weight = s.measurement_weight;
    o.process_weight = s.process_weight;
    o.state_arrival_weight = s.state_arrival_weight;
    o.theta_prior_weight = s.theta_prior_weight;
    o.theta_bounds = s.theta_bounds;
    o.theta_arrival = arrival_options;
    o.warm_start = s.warm_start_estimator;
    o.name = s.name + "_mhe";
    o.solver = s.estimator;
    mhe = std::make_unique<MovingHorizonEstimator>(s.model, theta_hat, Y.col(0), o);
  }
  std::vector<double> mhe_iterations;

  auto planning_problem = [&](const Vector& x_start) {
    ProblemDefinition def;
    def.name = s.name + "_plan";
    def.stages.assign(N, {s.model, s.stage_cost});
    def.terminal_cost = s.terminal_cost;
    def.x0 = x_start;
    def.theta = theta_hat;
    def.theta_bounds = s.theta_bounds;
    def.control_bounds = s.control_bounds;
    def.initial_controls = plan;
    return Problem(std::move(def));
  };
  PddpOptions ddp = s.planner;
  ddp.optimize_parameters = false;

  for (int k = 0; k < s.steps; ++k) {
    if (k == s.change_step) theta_plant = s.theta_after;
    if (controller == AdaptiveController::kOracle) theta_hat = theta_plant;
    const auto t0 = Clock::now();
    double estimation_s = 0.0;  // the estimator's part of this step (the joint PDDP: its arrival update)
    const int h = std::min(s.estimation_window, k);
    const bool estimate = (controller == AdaptiveController::kTwoStage || controller == AdaptiveController::kJoint) &&
                          h >= s.min_window;
    std::string status;
    Vector u(nu);
    // The plan starts from the measurement, or from the model's prediction if it was lost.
    Vector x_start = Y.col(k);
    if (!x_start.allFinite()) {
      x_start.resize(nx);
      s.model->Evaluate(previous_start, U_applied.col(k - 1), theta_hat, x_start);
    }
    if (estimate && controller == AdaptiveController::kTwoStage) {
      const auto estimation_start = Clock::now();
      const MheWindowReport& window = mhe->Estimate();
      if (window.status == SolveStatus::kConverged || window.status == SolveStatus::kMaxIterations) {
        theta_hat = mhe->theta();
        x_start = mhe->state();
        if (!window.arrival_note.empty()) status += window.arrival_note + "; ";
      } else {
        ++result.estimator_failures;
        status = "estimator " + SolveStatusName(window.status) + " (" + window.reason + "); ";
      }
      estimation_s = SecondsSince(estimation_start);
      mhe_iterations.push_back(window.iterations);
    }
    if (estimate && controller == AdaptiveController::kJoint) {
      // Window stages (controls fixed by equal bounds, measurement residuals), then the plan;
      // with joint_plan_from_measurement stage h is the reset onto y_k and the plan begins at h + 1.
      const int np_prime = np + nx;
      const bool reset = s.joint_plan_from_measurement && Y.col(k).allFinite();
      const int plan_start = reset ? h + 1 : h;
      const auto padded = std::make_shared<const PaddedDynamics>(s.model, nx);
      // the cost of a stage (base: a planning stage's) with the measurement residual of Y's column
      // `measured` (none for -1 or a lost measurement)
      auto stage_cost = [&](std::shared_ptr<const CostModel> base, int measured) {
        const bool seen = measured >= 0 && Y.col(measured).allFinite();
        return std::make_shared<const AugmentedCost>(std::move(base), nx, nu, np, np_prime,
                                                     seen ? Vector(Y.col(measured)) : Vector(),
                                                     seen ? s.measurement_weight : Vector(), Vector(), Vector());
      };
      ProblemDefinition def;
      def.name = s.name + "_joint";
      for (int j = 0; j < plan_start + N; ++j) {
        if (j < h) {
          const Vector fixed = U_applied.col(k - h + j);
          def.stage_control_bounds.push_back(Bounds::Box(fixed, fixed));
          def.stages.push_back({padded, stage_cost(nullptr, k - h + j)});
        } else if (reset && j == h) {  // the prediction's residual against y_k, then x⁺ = y_k (control held at 0)
          def.stage_control_bounds.push_back(Bounds::Box(Vector::Zero(nu), Vector::Zero(nu)));
          def.stages.push_back({std::make_shared<const ResetDynamics>(Vector(Y.col(k)), nu, np_prime),
                                stage_cost(nullptr, k)});
        } else {
          def.stage_control_bounds.push_back(s.control_bounds.size() ? s.control_bounds : Bounds::Unbounded(nu));
          def.stages.push_back({padded, stage_cost(s.stage_cost, !reset && j == h ? k : -1)});
        }
      }
      def.terminal_cost = std::make_shared<const AugmentedCost>(s.terminal_cost, nx, 0, np, np_prime, Vector(), Vector(),
                                                                theta_hat, s.theta_prior_weight,
                                                                arrival.information());
      def.initial_state = MakeTrailingInitialState(nx, np_prime);
      def.theta.resize(np_prime);
      def.theta << theta_hat,
          (have_window_start || !Y.col(k - h).allFinite() ? estimated_window_start : Vector(Y.col(k - h)));
      Vector lower = Vector::Constant(np_prime, -INFINITY), upper = Vector::Constant(np_prime, INFINITY);
      if (s.theta_bounds.size()) {
        lower.head(np) = s.theta_bounds.lower;
        upper.head(np) = s.theta_bounds.upper;
      }
      def.theta_bounds = Bounds::Box(lower, upper);
      Matrix guess = Matrix::Zero(nu, plan_start + N);  // the reset stage's control: 0
      guess.leftCols(h) = U_applied.middleCols(k - h, h);
      guess.rightCols(N) = plan;
      def.initial_controls = guess;
      PddpOptions joint = s.planner;
      joint.optimize_parameters = true;
      const SolveReport r = PddpSolver(Problem(std::move(def)), joint).Solve();
      if (r.usable() && r.theta.allFinite()) {
        theta_hat = r.theta.head(np);
        u = r.controls.col(plan_start);
        plan = r.controls.rightCols(N);
        status += SolveStatusName(r.status);
        // The next window starts one stage later once it is full (else at the same state).
        const int shift = h == s.estimation_window ? 1 : 0;
        estimated_window_start = r.states.col(shift);
        have_window_start = true;
        // The window's data, for the arrival cost: the joint problem's model is exact (no
        // process noise), which a process weight far above the measurements' stands for.
        EstimationWindow data;
        data.dynamics.assign(h, s.model);
        data.controls = U_applied.middleCols(k - h, h);
        data.measurements = Y.middleCols(k - h, h + 1);
        data.measured.assign(h + 1, true);
        for (int j = 0; j <= h; ++j)
          if (!data.measurements.col(j).allFinite()) {
            data.measured[j] = false;
            data.measurements.col(j).setZero();
          }
        data.measurement_weight = s.measurement_weight;
        data.process_weight = Vector::Constant(nx, 100.0 * s.measurement_weight.maxCoeff());
        data.arrival_state = r.states.col(0);
        data.arrival_weight = Vector::Zero(nx);
        data.theta_prior = theta_hat;
        data.theta_prior_weight = Vector::Zero(np);
        data.theta_guess = theta_hat;
        const auto update_start = Clock::now();
        status.insert(0, arrival.Update(k, h, data, r.states.leftCols(h + 1), theta_hat));
        estimation_s = SecondsSince(update_start);
      } else {
        ++result.estimator_failures;
        status += "joint " + SolveStatusName(r.status) + "; ";
      }
      if (!r.usable()) {
        const SolveReport fallback = PddpSolver(planning_problem(x_start), ddp).Solve(plan, theta_hat);
        u = fallback.controls.col(0);
        plan = fallback.controls;
        status += SolveStatusName(fallback.status);
      }
    } else {
      const SolveReport r = PddpSolver(planning_problem(x_start), ddp).Solve(plan, theta_hat);
      status += SolveStatusName(r.status);
      if (r.usable()) {
        u = r.controls.col(0);
        plan = r.controls;
      } else {
        u = plan.col(0);  // keep the previous plan's next control, and plan afresh next step
        plan = cold_plan;
      }
    }
    previous_start = x_start;
    const double ms = 1e3 * SecondsSince(t0);
    solve_ms.push_back(ms);
    estimation_ms.push_back(1e3 * estimation_s);
    // Shift the plan for the next warm start (repeat the last control).
    if (plan.cols() != N) plan = cold_plan;
    Matrix shifted(nu, N);
    shifted.leftCols(N - 1) = plan.rightCols(N - 1);
    shifted.col(N - 1) = plan.col(N - 1);
    plan = shifted;
    // The plant.
    U_applied.col(k) = u;
    s.model->Evaluate(X.col(k), u, theta_plant, X.col(k + 1));
    X.col(k + 1) += noise(s.process_noise);
    Y.col(k + 1) = X.col(k + 1) + noise(s.measurement_noise);
    if (std::find(s.measurement_dropouts.begin(), s.measurement_dropouts.end(), k + 1) != s.measurement_dropouts.end())
      Y.col(k + 1).setConstant(NAN);
    if (mhe) mhe->Push(u, Y.col(k + 1));
    result.cost += s.stage_cost->Evaluate(X.col(k), u, theta_plant);
    result.trace.push_back({k, k * s.time_step, X.col(k), Y.col(k), u, theta_hat, ms, 1e3 * estimation_s, status});
  }
  FinishRun(s, X, Y, theta_hat, theta_plant, result);
  // From the run's midpoint, or once the window holds only data after a change of θ.
  const int judged_from = std::max(s.steps / 2, s.change_step >= 0 ? s.change_step + s.estimation_window : 0);
  for (const ClosedLoopStep& step : result.trace) {
    if (step.step < judged_from) continue;
    const Vector& truth = s.change_step >= 0 && step.step >= s.change_step ? s.theta_after : s.theta_true;
    result.theta_error_second_half =
        std::max(result.theta_error_second_half,
                 ((step.theta_estimate - truth).cwiseAbs().array() / truth.cwiseAbs().array().max(1e-12)).maxCoeff());
  }
  result.solve_ms_median = Quantile(solve_ms, 0.5);
  result.solve_ms_p95 = Quantile(solve_ms, 0.95);
  result.solve_ms_max = Quantile(solve_ms, 1.0);
  result.estimation_ms_median = Quantile(estimation_ms, 0.5);
  result.estimation_ms_p95 = Quantile(estimation_ms, 0.95);
  std::vector<double> planning_ms(solve_ms.size());
  for (size_t i = 0; i < solve_ms.size(); ++i) planning_ms[i] = solve_ms[i] - estimation_ms[i];
  result.planning_ms_median = Quantile(planning_ms, 0.5);
  result.estimator_iterations_median = Quantile(mhe_iterations, 0.5);
  return result;
}

ClosedLoopResult RunOpenLoop(const AdaptiveMpcScenario& s, AdaptiveController controller, int iterations) {
  Check(s);
  if (controller != AdaptiveController::kFixedWrong && controller != AdaptiveController::kOracle) {
    throw InvalidProblemError("controller", "an open-loop plan is for the fixed-model controllers (" +
                                                ControllerName(AdaptiveController::kFixedWrong) + ", " +
                                                ControllerName(AdaptiveController::kOracle) + ")");
  }
  if (iterations < 1) throw InvalidProblemError("iterations", "must be >= 1, got " + std::to_string(iterations));
  const int nx = s.model->nx();
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const Vector theta = controller == AdaptiveController::kOracle ? s.theta_true : s.theta_initial;
  ClosedLoopResult result;
  result.scenario = s.name;
  result.controller = ControllerName(controller);

  const Vector guess = ControlGuess(s);
  ProblemDefinition def;
  def.name = s.name + "_open_loop_plan";
  def.stages.assign(s.steps, {s.model, s.stage_cost});
  def.terminal_cost = s.terminal_cost;
  def.x0 = s.x0;  // the plan is made before the first measurement, on the known start
  def.theta = theta;
  def.theta_bounds = s.theta_bounds;
  def.control_bounds = s.control_bounds;
  def.initial_controls = guess.replicate(1, s.steps);
  PddpOptions options = s.planner;
  options.optimize_parameters = false;
  options.max_iterations = iterations;
  const auto start = Clock::now();
  const SolveReport plan = PddpSolver(Problem(std::move(def)), options).Solve();
  const double ms = 1e3 * SecondsSince(start);
  // A solve that stopped in a line-search failure still returns its last accepted iterate: that
  // is the plan (the status says how it ended); only a non-finite one leaves the guess.
  const bool have_plan = plan.controls.cols() == s.steps && plan.controls.allFinite();
  const Matrix U = have_plan ? plan.controls : Matrix(guess.replicate(1, s.steps));
  const std::string status = (have_plan ? "" : "plan ") + SolveStatusName(plan.status) + (have_plan ? "" : "; the guess");

  Matrix X(nx, s.steps + 1);
  X.col(0) = s.x0;
  for (int k = 0; k < s.steps; ++k) {
    const Vector& theta_plant = k >= s.change_step && s.change_step >= 0 ? s.theta_after : s.theta_true;
    s.model->Evaluate(X.col(k), U.col(k), theta_plant, X.col(k + 1));
    X.col(k + 1) += Vector(Vector::NullaryExpr(nx, [&] { return s.process_noise * gauss(rng); }));
    result.cost += s.stage_cost->Evaluate(X.col(k), U.col(k), theta_plant);
    result.trace.push_back({k, k * s.time_step, X.col(k), X.col(k), U.col(k), theta, k == 0 ? ms : 0.0, 0.0,
                            k == 0 ? status : "open loop"});
  }
  const Vector& theta_end = s.change_step >= 0 ? s.theta_after : s.theta_true;
  FinishRun(s, X, X, theta, theta_end, result);  // measurements play no part: the states stand in
  result.theta_error_second_half = result.final_theta_error;
  if (s.change_step >= 0) {  // before the change θ_true applied
    result.theta_error_second_half = std::max(result.theta_error_second_half,
                                              (theta - s.theta_true).lpNorm<Eigen::Infinity>() /
                                                  std::max(1e-12, s.theta_true.lpNorm<Eigen::Infinity>()));
  }
  // The one plan is the run's only solve.
  result.solve_ms_median = result.solve_ms_p95 = result.solve_ms_max = result.planning_ms_median = ms;
  return result;
}

}  // namespace ocp
