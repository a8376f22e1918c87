#include "adaptive_mpc.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "mpc/moving_horizon_estimator.h"
#include "mpc/theta_arrival.h"
#include "ocp/least_squares_form.h"
#include "ocp/timing.h"

namespace ocp {
namespace {

// A model of θ (np entries) seen as a model of θ' = (θ, extra entries it ignores).
class PaddedDynamics final : public DynamicsModel {
 public:
  PaddedDynamics(std::shared_ptr<const DynamicsModel> base, int extra)
      : DynamicsModel(base->nx(), base->nu(), base->np() + extra), base_(std::move(base)) {}
  void Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, VectorRef out) const override {
    base_->Evaluate(x, u, p.head(base_->np()), out);
  }
  void Jacobian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, VectorRef out,
                MatrixRef J) const override {
    J.setZero();
    base_->Jacobian(x, u, p.head(base_->np()), out, J.leftCols(base_->nz()));
  }
  void WeightedHessian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                       const ConstVectorRef& lambda, MatrixRef H) const override {
    H.setZero();
    base_->WeightedHessian(x, u, p.head(base_->np()), lambda, H.topLeftCorner(base_->nz(), base_->nz()));
  }
  bool HasSecondDerivatives() const override { return base_->HasSecondDerivatives(); }
  DerivativeSource derivative_source() const override { return base_->derivative_source(); }

 private:
  std::shared_ptr<const DynamicsModel> base_;
};

// base(x, u; θ'.head(np_base)) (or 0) + ½‖W_x (x − x̄)‖² + ½ dᵀΠ d, d = θ'.head(np_base) − θ̄,
// Π = diag(W_θ²) + the optional information (an arrival cost's).
class AugmentedCost final : public CostModel {
 public:
  AugmentedCost(std::shared_ptr<const CostModel> base, int nx, int nu, int np_base, int np_total, Vector x_target,
                Vector x_weight, Vector theta_target, Vector theta_weight, const Matrix& theta_information = Matrix())
      : CostModel(nx, nu, np_total), base_(std::move(base)), q_(np_base), xt_(std::move(x_target)),
        wx_(std::move(x_weight)), tt_(std::move(theta_target)) {
    if (theta_weight.size()) {
      pi_ = Matrix::Zero(q_, q_);
      pi_.diagonal() = theta_weight.array().square().matrix();
      if (theta_information.size()) pi_ += theta_information;
    }
  }
  double Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p) const override {
    double v = base_ ? base_->Evaluate(x, u, p.head(q_)) : 0.0;
    if (wx_.size()) v += 0.5 * (wx_.array() * (x - xt_).array()).square().sum();
    for (int i = 0; i < pi_.rows(); ++i)  // without temporaries: evaluated in every iteration
      for (int j = 0; j < pi_.cols(); ++j) v += 0.5 * (p[i] - tt_[i]) * pi_(i, j) * (p[j] - tt_[j]);
    return v;
  }
  double Gradient(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, VectorRef g) const override {
    g.setZero();
    if (base_) {
      Vector& gb = Scratch(base_->nz());
      base_->Gradient(x, u, p.head(q_), gb);
      g.head(base_->nz()) = gb;
    }
    if (wx_.size()) g.head(nx()) += (wx_.array().square() * (x - xt_).array()).matrix();
    for (int i = 0; i < pi_.rows(); ++i)
      for (int j = 0; j < pi_.cols(); ++j) g[nx() + nu() + i] += pi_(i, j) * (p[j] - tt_[j]);
    return Evaluate(x, u, p);
  }
  double GradientAndHessian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, VectorRef g,
                            MatrixRef H) const override {
    H.setZero();
    if (base_) {
      thread_local Matrix hb;
      hb.resize(base_->nz(), base_->nz());
      Vector& gb = Scratch(base_->nz());
      base_->GradientAndHessian(x, u, p.head(q_), gb, hb);
      H.topLeftCorner(base_->nz(), base_->nz()) = hb;
    }
    for (int i = 0; i < wx_.size(); ++i) H(i, i) += wx_[i] * wx_[i];
    if (pi_.size()) H.block(nx() + nu(), nx() + nu(), q_, q_) += pi_;
    return Gradient(x, u, p, g);
  }
  DerivativeSource derivative_source() const override {
    return base_ ? base_->derivative_source() : DerivativeSource::kAnalytic;
  }

 private:
  static Vector& Scratch(int n) {
    thread_local Vector v;
    v.resize(n);
    return v;
  }
  std::shared_ptr<const CostModel> base_;
  int q_;
  Vector xt_, wx_, tt_;
  Matrix pi_;  // Π (empty: no θ prior)
};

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
  Vector guess = s.initial_control.size() == nu ? s.initial_control : Vector(Vector::Zero(nu));
  if (s.control_bounds.size()) guess = guess.cwiseMax(s.control_bounds.lower).cwiseMin(s.control_bounds.upper);
  const Matrix cold_plan = guess.replicate(1, N);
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
      // Window stages (controls fixed by equal bounds, measurement residuals), then the plan.
      const int np_prime = np + nx;
      const auto padded = std::make_shared<const PaddedDynamics>(s.model, nx);
      ProblemDefinition def;
      def.name = s.name + "_joint";
      for (int j = 0; j < h + N; ++j) {
        std::shared_ptr<const CostModel> cost;
        if (j < h) {
          const bool seen = Y.col(k - h + j).allFinite();  // a lost measurement carries no residual
          cost = std::make_shared<const AugmentedCost>(nullptr, nx, nu, np, np_prime,
                                                       seen ? Vector(Y.col(k - h + j)) : Vector(),
                                                       seen ? s.measurement_weight : Vector(), Vector(), Vector());
          const Vector fixed = U_applied.col(k - h + j);
          def.stage_control_bounds.push_back(Bounds::Box(fixed, fixed));
        } else {
          cost = std::make_shared<const AugmentedCost>(s.stage_cost, nx, nu, np, np_prime,
                                                       j == h && Y.col(k).allFinite() ? Vector(Y.col(k)) : Vector(),
                                                       j == h && Y.col(k).allFinite() ? s.measurement_weight : Vector(),
                                                       Vector(), Vector());
          def.stage_control_bounds.push_back(s.control_bounds.size() ? s.control_bounds : Bounds::Unbounded(nu));
        }
        def.stages.push_back({padded, cost});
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
      Matrix guess(nu, h + N);
      guess << U_applied.middleCols(k - h, h), plan;
      def.initial_controls = guess;
      PddpOptions joint = s.planner;
      joint.optimize_parameters = true;
      const SolveReport r = PddpSolver(Problem(std::move(def)), joint).Solve();
      if (r.usable() && r.theta.allFinite()) {
        theta_hat = r.theta.head(np);
        u = r.controls.col(h);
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
  result.cost += s.terminal_cost->Evaluate(X.col(s.steps), Vector(), theta_plant);
  result.trace.push_back({s.steps, s.steps * s.time_step, X.col(s.steps), Y.col(s.steps), Vector::Zero(nu), theta_hat,
                          0.0, 0.0, ""});
  result.success = s.success(X);
  result.final_theta_error =
      (theta_hat - theta_plant).lpNorm<Eigen::Infinity>() / std::max(1e-12, theta_plant.lpNorm<Eigen::Infinity>());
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

}  // namespace ocp
