#include "reduced_space_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nlopt_status.h"
#include "ocp/initial_guess.h"
#include "ocp/kkt_residual.h"
#include "ocp/shooting_form.h"
#include "ocp/timing.h"

namespace ocp {

bool NloptReducedOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(gradient_tolerance > 0.0 && std::isfinite(gradient_tolerance))) return fail("gradient_tolerance must be finite and > 0");
  if (!(relative_cost_tolerance >= 0.0 && std::isfinite(relative_cost_tolerance))) return fail("relative_cost_tolerance must be finite and >= 0");
  if (!(relative_step_tolerance >= 0.0 && std::isfinite(relative_step_tolerance))) return fail("relative_step_tolerance must be finite and >= 0");
  if (max_evaluations < 1) return fail("max_evaluations must be >= 1");
  if (lbfgs_memory < 1) return fail("lbfgs_memory must be >= 1");
  if (!(kkt_certification_tolerance >= 0.0 && std::isfinite(kkt_certification_tolerance)))
    return fail("kkt_certification_tolerance must be finite and >= 0");
  return true;
}

NloptReducedSolver::NloptReducedSolver(Problem problem, NloptReducedOptions options)
    : problem_(std::move(problem)), options_(options) {}

std::string NloptReducedSolver::name() const {
  const char* base = options_.algorithm == NloptReducedOptions::Algorithm::kSlsqp   ? "slsqp"
                     : options_.algorithm == NloptReducedOptions::Algorithm::kLbfgs ? "lbfgs"
                                                                                     : "mma";
  return std::string(base) + (options_.optimize_parameters || problem_.np() == 0 ? "" : "-fixed-theta");
}

SolveReport NloptReducedSolver::Solve() { return Solve(problem_.initial_controls(), problem_.nominal_theta()); }

SolveReport NloptReducedSolver::Solve(const Matrix& initial_controls, const Vector& initial_theta) {
  SolveReport report = SolveUnchecked(initial_controls, initial_theta);
  ApplyStatusRule(&report);  // solve_report.h: one rule for every solver's status
  return report;
}

SolveReport NloptReducedSolver::SolveUnchecked(const Matrix& initial_controls, const Vector& initial_theta) {
  const Clock::time_point start = Clock::now();
  SolveReport report;
  report.solver = name();
  report.derivative_source = DerivativeSourceName(problem_.dynamics(0).derivative_source());
  if (!ValidateSolveInputs(options_, problem_, initial_controls, initial_theta, report)) return report;
  const Problem& p = problem_;
  if (const std::string constraints = p.ConstraintsBeyondBoxes(); !constraints.empty()) {
    report.status = SolveStatus::kInvalidProblem;
    report.reason = "the reduced-space NLopt baselines take control and parameter bounds only, not " + constraints;
    return report;
  }
  const int T = p.horizon(), nu = p.nu(), np = options_.optimize_parameters ? p.np() : 0;
  const int n = T * nu + np;
  const ShootingForm shooting(p);

  // z = (u_0, ..., u_{T-1}, θ): U is column-major nu × T, so its columns are the first T·nu entries.
  std::vector<double> z(n), lower(n), upper(n);
  Matrix U = initial_controls, grad_U;
  Vector theta = initial_theta.cwiseMax(p.theta_bounds().lower).cwiseMin(p.theta_bounds().upper), grad_theta;
  for (int t = 0; t < T; ++t) {
    for (int i = 0; i < nu; ++i) {
      lower[t * nu + i] = p.control_bounds(t).lower[i];
      upper[t * nu + i] = p.control_bounds(t).upper[i];
      z[t * nu + i] = std::clamp(U(i, t), lower[t * nu + i], upper[t * nu + i]);
    }
  }
  for (int i = 0; i < np; ++i) {
    lower[T * nu + i] = p.theta_bounds().lower[i];
    upper[T * nu + i] = p.theta_bounds().upper[i];
    z[T * nu + i] = theta[i];
  }
  auto unpack = [&](const double* x) {
    U = Eigen::Map<const Matrix>(x, nu, T);
    if (np > 0) theta = Eigen::Map<const Vector>(x + T * nu, np);
  };
  unpack(z.data());
  {
    Matrix X;
    report.initial_cost = shooting.Rollout(U, theta, X) ? shooting.Cost(X, U, theta) : NAN;
  }

  double last_stationarity = NAN;
  auto objective = [&](const double* x, double* grad) -> double {
    const auto t0 = Clock::now();
    unpack(x);
    const double J = shooting.ReducedGradient(U, theta, grad_U, grad_theta);
    report.timing.derivatives_s += SecondsSince(t0);
    ++report.function_evaluations;
    if (!std::isfinite(J)) return HUGE_VAL;  // NLopt backs off from a diverged rollout
    if (grad) {
      Eigen::Map<Matrix>(grad, nu, T) = grad_U;
      if (np > 0) Eigen::Map<Vector>(grad + T * nu, np) = grad_theta;
    }
    last_stationarity = shooting.ProjectedGradientNorm(U, theta, grad_U, grad_theta, np > 0);
    report.history.push_back({report.function_evaluations, SecondsSince(start), J, 0.0, last_stationarity, 0.0, 0.0});
    if (options_.verbose && report.function_evaluations % 100 == 1)
      std::fprintf(stderr, "%s eval %6d J %.10e proj. gradient %.2e\n", report.solver.c_str(),
                   report.function_evaluations, J, last_stationarity);
    return J;
  };
  nlopt_support::MinimizeSettings settings;
  settings.algorithm = options_.algorithm == NloptReducedOptions::Algorithm::kSlsqp   ? nlopt::LD_SLSQP
                       : options_.algorithm == NloptReducedOptions::Algorithm::kLbfgs ? nlopt::LD_LBFGS
                                                                                       : nlopt::LD_MMA;
  settings.lower = lower;
  settings.upper = upper;
  settings.relative_cost_tolerance = options_.relative_cost_tolerance;
  settings.relative_step_tolerance = options_.relative_step_tolerance;
  settings.max_evaluations = options_.max_evaluations;
  if (options_.algorithm == NloptReducedOptions::Algorithm::kLbfgs) settings.vector_storage = options_.lbfgs_memory;
  const nlopt_support::Outcome outcome = nlopt_support::Minimize(settings, objective, z);

  // Report at the best point NLopt returns (z holds it also after most exceptions).
  unpack(z.data());
  Matrix X;
  const bool finite = shooting.Rollout(U, theta, X);
  report.iterations = report.function_evaluations;
  report.controls = U;
  report.theta = theta;
  report.states = X;
  report.timing.total_s = SecondsSince(start);
  if (!finite) {
    report.status = SolveStatus::kDiverged;
    report.reason = "final rollout is not finite (" + outcome.message + ")";
    return report;
  }
  report.cost = shooting.ReducedGradient(U, theta, grad_U, grad_theta);
  report.stationarity = shooting.ProjectedGradientNorm(U, theta, grad_U, grad_theta, np > 0);
  report.max_bound_violation = shooting.InequalityViolation(X, U, theta);
  nlopt_support::SetStatus(
      outcome, report.stationarity,
      nlopt_support::GradientThreshold(options_.gradient_tolerance, report.cost,
                                       Eigen::Map<const Eigen::VectorXd>(z.data(), static_cast<Eigen::Index>(z.size()))),
      report);
  // NLopt stops on relative changes, and L-BFGS's line search ends in a generic failure near an
  // optimum; where that leaves a correct answer a numerical failure (measured: L-BFGS on the LQR
  // at J* to 5e-9, ftol reached with a projected gradient of 5.5e-7 against 1e-7; on the pendulum
  // window "nlopt failure" at KKT error 1.1e-7), the independent check judges the point.
  if (report.status == SolveStatus::kNumericalFailure && outcome.at_iterate &&
      options_.kkt_certification_tolerance > 0.0) {
    const KktCertification kkt =
        CertifyByKktError(TranscriptionForm(p), X, U, theta, np == 0, options_.kkt_certification_tolerance);
    if (kkt.certified) {
      report.status = SolveStatus::kConverged;
      report.reason = "acceptable: " + report.reason + kkt.text;
    } else {
      report.reason += kkt.text;
    }
  }
  return report;
}

}  // namespace ocp
