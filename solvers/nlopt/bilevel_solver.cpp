#include "bilevel_solver.h"

#include <cmath>
#include <cstdio>

#include "nlopt_status.h"
#include "ocp/initial_guess.h"
#include "ocp/shooting_form.h"
#include "ocp/timing.h"

namespace ocp {
namespace {

// ‖θ − P(θ − g)‖∞: the first-order measure of the outer, box-constrained problem.
double ThetaProjectedGradient(const Vector& theta, const Vector& gradient, const Bounds& bounds) {
  return (theta - (theta - gradient).cwiseMax(bounds.lower).cwiseMin(bounds.upper)).lpNorm<Eigen::Infinity>();
}

}  // namespace

bool BilevelOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!inner.IsValid(why)) {
    if (why) *why = "inner: " + *why;
    return false;
  }
  if (!(gradient_tolerance > 0.0 && std::isfinite(gradient_tolerance))) return fail("gradient_tolerance must be finite and > 0");
  if (!(relative_cost_tolerance >= 0.0 && std::isfinite(relative_cost_tolerance))) return fail("relative_cost_tolerance must be finite and >= 0");
  if (!(relative_step_tolerance >= 0.0 && std::isfinite(relative_step_tolerance))) return fail("relative_step_tolerance must be finite and >= 0");
  if (max_outer_evaluations < 1) return fail("max_outer_evaluations must be >= 1");
  return true;
}

BilevelSolver::BilevelSolver(Problem problem, BilevelOptions options) : problem_(std::move(problem)), options_(options) {
  options_.inner.optimize_parameters = false;
}

std::string BilevelSolver::name() const {
  const char* outer = options_.outer == BilevelOptions::Outer::kLbfgs   ? "lbfgs"
                      : options_.outer == BilevelOptions::Outer::kSlsqp ? "slsqp"
                                                                        : "bobyqa";
  const bool gauss_newton = options_.inner.second_order == PddpOptions::SecondOrder::kGaussNewton;
  return std::string("bilevel-") + outer + (gauss_newton ? "-ilqr" : "");
}

double BilevelSolver::OptimalCost(const Vector& theta, Matrix& controls, Vector* gradient, std::string* reason,
                                  int* inner_iterations) const {
  const SolveReport inner = PddpSolver(problem_, options_.inner).Solve(controls, theta);
  if (inner_iterations) *inner_iterations += inner.iterations;
  if (inner.status != SolveStatus::kConverged) {
    if (reason) *reason = "inner " + inner.solver + " did not converge: " + inner.reason;
    return NAN;
  }
  controls = inner.controls;
  if (gradient) {
    Matrix grad_U;
    ShootingForm(problem_).ReducedGradient(controls, theta, grad_U, *gradient);
  }
  return inner.cost;
}

SolveReport BilevelSolver::Solve() { return Solve(problem_.initial_controls(), problem_.nominal_theta()); }

SolveReport BilevelSolver::Solve(const Matrix& initial_controls, const Vector& initial_theta) {
  SolveReport report = SolveUnchecked(initial_controls, initial_theta);
  ApplyStatusRule(&report);  // solve_report.h: one rule for every solver's status
  return report;
}

SolveReport BilevelSolver::SolveUnchecked(const Matrix& initial_controls, const Vector& initial_theta) {
  const Clock::time_point start = Clock::now();
  SolveReport report;
  report.solver = name();
  report.derivative_source = DerivativeSourceName(problem_.dynamics(0).derivative_source());
  if (!ValidateSolveInputs(options_, problem_, initial_controls, initial_theta, report)) return report;
  const Problem& p = problem_;
  const int np = p.np();
  if (np == 0) {
    report.status = SolveStatus::kInvalidProblem;
    report.reason = "the bilevel solver needs parameters (np >= 1); use ddp for np = 0";
    return report;
  }
  if (const std::string constraints = p.ConstraintsBeyondBoxes(); !constraints.empty()) {
    report.status = SolveStatus::kInvalidProblem;
    report.reason = "the bilevel solver's inner DDP takes control and parameter bounds only, not " + constraints;
    return report;
  }
  const ShootingForm shooting(p);
  Matrix U = initial_controls;
  Vector theta = initial_theta.cwiseMax(p.theta_bounds().lower).cwiseMin(p.theta_bounds().upper), gradient(np);
  {
    Matrix X;
    report.initial_cost = shooting.Rollout(U, theta, X) ? shooting.Cost(X, U, theta) : NAN;
  }
  std::vector<double> z(theta.data(), theta.data() + np);
  std::vector<double> lower(p.theta_bounds().lower.data(), p.theta_bounds().lower.data() + np);
  std::vector<double> upper(p.theta_bounds().upper.data(), p.theta_bounds().upper.data() + np);
  std::string stop_reason;
  // The best evaluation so far (J*, θ, U*): what the report describes. Re-solving at NLopt's
  // returned θ could land the nonconvex inner problem in another local minimum.
  double best_cost = INFINITY;
  Vector best_theta = theta, best_gradient = Vector::Zero(np);
  Matrix best_controls = U;

  auto objective = [&](const double* x, double* grad) -> double {
    const Vector at = Eigen::Map<const Vector>(x, np);
    const auto t0 = Clock::now();
    const double J = OptimalCost(at, U, &gradient, &stop_reason, &report.iterations);
    report.timing.backward_s += SecondsSince(t0);
    ++report.outer_iterations;
    ++report.function_evaluations;
    if (!std::isfinite(J)) throw nlopt::forced_stop();  // the inner solve failed: stop_reason says why
    if (grad) Eigen::Map<Vector>(grad, np) = gradient;
    if (J < best_cost) {
      best_cost = J;
      best_theta = at;
      best_controls = U;
      best_gradient = gradient;
    }
    const double stationarity = ThetaProjectedGradient(at, gradient, p.theta_bounds());
    report.history.push_back({report.outer_iterations, SecondsSince(start), J, 0.0, stationarity, 0.0, 0.0});
    if (options_.verbose)
      std::fprintf(stderr, "%s outer %4d J* %.12e |P grad| %.2e theta[0] %.10g\n", report.solver.c_str(),
                   report.outer_iterations, J, stationarity, at[0]);
    return J;
  };
  nlopt_support::MinimizeSettings settings;
  settings.algorithm = options_.outer == BilevelOptions::Outer::kLbfgs   ? nlopt::LD_LBFGS
                       : options_.outer == BilevelOptions::Outer::kSlsqp ? nlopt::LD_SLSQP
                                                                         : nlopt::LN_BOBYQA;
  settings.lower = lower;
  settings.upper = upper;
  settings.relative_cost_tolerance = options_.relative_cost_tolerance;
  settings.relative_step_tolerance = options_.relative_step_tolerance;
  settings.max_evaluations = options_.max_outer_evaluations;
  const nlopt_support::Outcome outcome = nlopt_support::Minimize(settings, objective, z);

  // The report at the best evaluated point.
  theta = best_theta;
  U = best_controls;
  Matrix X;
  shooting.Rollout(U, theta, X);
  report.controls = U;
  report.theta = theta;
  report.states = X;
  report.timing.total_s = SecondsSince(start);
  const double J = best_cost;
  if (!std::isfinite(J)) {
    report.status = SolveStatus::kNumericalFailure;
    report.reason = stop_reason;
    return report;
  }
  report.cost = J;
  Matrix grad_U;
  shooting.ReducedGradient(U, theta, grad_U, gradient);
  report.stationarity = shooting.ProjectedGradientNorm(U, theta, grad_U, gradient, true);  // (U, θ)
  report.max_bound_violation = shooting.InequalityViolation(X, U, theta);
  if (!stop_reason.empty()) {
    report.status = SolveStatus::kNumericalFailure;
    report.reason = stop_reason;
  } else {
    nlopt_support::SetStatus(outcome, ThetaProjectedGradient(theta, best_gradient, p.theta_bounds()),
                             nlopt_support::GradientThreshold(options_.gradient_tolerance, J, theta), report);
  }
  return report;
}

}  // namespace ocp
