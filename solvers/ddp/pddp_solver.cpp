#include "pddp_solver.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "box_qp.h"
#include "ocp/shooting_form.h"

namespace ocp {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }
// A number for a reason string (%g: keeps tiny values readable).
std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}
constexpr double kInf = std::numeric_limits<double>::infinity();

// Everything a solve needs, sized once before the first iteration.
struct Workspace {
  Workspace(const Problem& p, int npo) : nx(p.nx()), nu(p.nu()), np(p.np()), npo(npo), T(p.horizon()) {
    const int nz = nx + nu + np, nzo = nx + nu + npo, ny = nx + npo;
    X.resize(nx, T + 1);
    X_trial.resize(nx, T + 1);
    U.resize(nu, T);
    U_trial.resize(nu, T);
    jac.assign(T, Matrix(nx, nz));
    cost_grad.assign(T, Vector(nz));
    cost_hess.assign(T, Matrix(nz, nz));
    k.assign(T, Vector::Zero(nu));
    K.assign(T, Matrix::Zero(nu, nx));
    M.assign(T, Matrix::Zero(nu, npo));
    terminal_grad.resize(nx + np);
    terminal_hess.resize(nx + np, nx + np);
    grad_U.resize(nu, T);
    grad_theta.resize(np);
    f.resize(nx);
    Vy.resize(ny);
    Vyy.resize(ny, ny);
    Qz.resize(nzo);
    Qzz.resize(nzo, nzo);
    P.resize(nx, nzo);
    dyn_hess.resize(nz, nz);
    Quu_reg.resize(nu, nu);
    Qyy.resize(ny, ny);
    Quy.resize(nu, ny);
    Qy.resize(ny);
    Ky.resize(nu, ny);
    QuuKy.resize(nu, ny);
    lower.resize(nu);
    upper.resize(nu);
    dx.resize(nx);
    dtheta.resize(npo);
    m = Vector::Zero(npo);
    W_theta.resize(npo);
    W_thetatheta.resize(npo, npo);
    theta_reg.resize(npo, npo);
    x0_jac.resize(nx, np);
    x0_hess.resize(np, np);
    rhs.resize(nu, ny);
  }
  int nx, nu, np, npo, T;
  Matrix X, X_trial, U, U_trial;
  Vector theta, theta_trial;
  std::vector<Matrix> jac;        // [F_x F_u F_θ] per stage
  std::vector<Vector> cost_grad;  // ∇_z ℓ_t
  std::vector<Matrix> cost_hess;  // ∇²_z ℓ_t
  std::vector<Vector> k;          // feedforward gains
  std::vector<Matrix> K, M;       // state and parameter feedback gains
  Vector terminal_grad;
  Matrix terminal_hess;
  Matrix grad_U;
  Vector grad_theta;
  // Backward-pass scratch.
  Vector f, Vy, Qz, Qy, lower, upper, dx, dtheta, m, W_theta;
  Matrix Vyy, Qzz, P, dyn_hess, Quu_reg, Qyy, Quy, Ky, QuuKy, W_thetatheta, theta_reg, x0_jac, x0_hess, rhs;
  BoxQp control_qp, theta_qp;
  double expected_linear = 0.0, expected_quadratic = 0.0;  // ΔJ(ε) = ε·linear + ε²·quadratic
};

}  // namespace

bool PddpOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (second_order != SecondOrder::kFull && second_order != SecondOrder::kGaussNewton)
    return fail("second_order: unknown value");
  if (max_iterations < 0) return fail("max_iterations = " + std::to_string(max_iterations) + ": must be >= 0");
  if (!(gradient_tolerance >= 0.0)) return fail("gradient_tolerance must be >= 0");
  if (!(cost_tolerance >= 0.0)) return fail("cost_tolerance must be >= 0");
  if (!(initial_regularization >= 0.0) || !std::isfinite(initial_regularization))
    return fail("initial_regularization must be finite and >= 0");
  if (!(min_regularization > 0.0)) return fail("min_regularization must be > 0");
  if (!(max_regularization > min_regularization)) return fail("max_regularization must exceed min_regularization");
  if (!(regularization_factor > 1.0)) return fail("regularization_factor must be > 1");
  if (!(armijo > 0.0 && armijo < 1.0)) return fail("armijo must lie in (0, 1)");
  if (max_line_search_steps < 1) return fail("max_line_search_steps must be >= 1");
  return true;
}

PddpSolver::PddpSolver(Problem problem, PddpOptions options)
    : problem_(std::move(problem)), options_(options) {}

std::string PddpSolver::name() const {
  const bool full = options_.second_order == PddpOptions::SecondOrder::kFull;
  if (options_.optimize_parameters && problem_.np() > 0) return full ? "pddp" : "pddp-gn";
  return full ? "ddp" : "ilqr";
}

SolveReport PddpSolver::Solve() { return Solve(problem_.initial_controls(), problem_.nominal_theta()); }

SolveReport PddpSolver::Solve(const Matrix& initial_controls, const Vector& initial_theta) {
  const Clock::time_point start = Clock::now();
  SolveReport report;
  report.solver = name();
  report.derivative_source = DerivativeSourceName(problem_.dynamics(0).derivative_source());
  std::string why;
  if (!options_.IsValid(&why)) {
    report.status = SolveStatus::kInvalidOptions;
    report.reason = why;
    return report;
  }
  const Problem& p = problem_;
  if (initial_controls.rows() != p.nu() || initial_controls.cols() != p.horizon() ||
      initial_theta.size() != p.np() || !initial_controls.allFinite() || !initial_theta.allFinite()) {
    report.status = SolveStatus::kInvalidProblem;
    report.reason = "initial guess: U must be a finite nu x T matrix and theta a finite np vector";
    return report;
  }

  const bool full = options_.second_order == PddpOptions::SecondOrder::kFull;
  bool use_dynamics_hessian = full;  // black-box models without second derivatives fall back to Gauss-Newton
  for (int t = 0; t < p.horizon(); ++t) use_dynamics_hessian = use_dynamics_hessian && p.dynamics(t).HasSecondDerivatives();
  const int npo = options_.optimize_parameters ? p.np() : 0;
  const int nx = p.nx(), nu = p.nu(), T = p.horizon(), nzo = nx + nu + npo, ny = nx + npo;
  const ShootingForm shooting(p);
  Workspace w(p, npo);

  // Start: project the guess on the bounds and roll it out.
  w.theta = initial_theta.cwiseMax(p.theta_bounds().lower).cwiseMin(p.theta_bounds().upper);
  for (int t = 0; t < T; ++t) {
    const Bounds& b = p.control_bounds(t);
    w.U.col(t) = initial_controls.col(t).cwiseMax(b.lower).cwiseMin(b.upper);
  }
  auto finish = [&](SolveStatus status, const std::string& reason) {
    report.status = status;
    report.reason = reason;
    report.theta = w.theta;
    report.states = w.X;
    report.controls = w.U;
    report.max_bound_violation = shooting.BoundViolation(w.X, w.U, w.theta);
    report.timing.total_s = Seconds(start);
    return report;
  };
  if (!shooting.Rollout(w.U, w.theta, w.X)) return finish(SolveStatus::kDiverged, "initial rollout is not finite");
  double cost = shooting.Cost(w.X, w.U, w.theta);
  report.initial_cost = report.cost = cost;
  if (!std::isfinite(cost)) return finish(SolveStatus::kDiverged, "initial cost is not finite");

  double mu = options_.initial_regularization;

  for (int iteration = 1; iteration <= options_.max_iterations + 1; ++iteration) {
    // ---- derivatives along the current trajectory, and the reduced gradient by the adjoint ----
    Clock::time_point phase = Clock::now();
    for (int t = 0; t < T; ++t) {
      p.dynamics(t).Jacobian(w.X.col(t), w.U.col(t), w.theta, w.f, w.jac[t]);
      p.stage_cost(t).GradientAndHessian(w.X.col(t), w.U.col(t), w.theta, w.cost_grad[t], w.cost_hess[t]);
    }
    p.terminal_cost().GradientAndHessian(w.X.col(T), Vector(), w.theta, w.terminal_grad, w.terminal_hess);
    {
      // λ_T = Φ_x; λ_t = ℓ_x + F_xᵀ λ_{t+1}; ∇_u J and ∇_θ J accumulate along the way.
      w.Vy.head(nx) = w.terminal_grad.head(nx);
      w.grad_theta = w.terminal_grad.tail(p.np());
      for (int t = T - 1; t >= 0; --t) {
        w.dx.noalias() = w.jac[t].leftCols(nx).transpose() * w.Vy.head(nx);
        w.grad_U.col(t) = w.cost_grad[t].segment(nx, nu);
        w.grad_U.col(t).noalias() += w.jac[t].middleCols(nx, nu).transpose() * w.Vy.head(nx);
        w.grad_theta += w.cost_grad[t].tail(p.np());
        w.grad_theta.noalias() += w.jac[t].rightCols(p.np()).transpose() * w.Vy.head(nx);
        w.Vy.head(nx) = w.cost_grad[t].head(nx) + w.dx;
      }
      if (p.has_parametric_initial_state() && p.np() > 0) {
        p.initial_state_model().Jacobian(w.theta, w.f, w.x0_jac);
        w.grad_theta.noalias() += w.x0_jac.transpose() * w.Vy.head(nx);
      }
    }
    report.timing.derivatives_s += Seconds(phase);
    const double stationarity = shooting.ProjectedGradientNorm(w.U, w.theta, w.grad_U, w.grad_theta, npo > 0);
    report.stationarity = stationarity;
    const double scale = std::max(1.0, std::abs(cost));
    if (report.history.empty()) {
      report.history.push_back({0, Seconds(start), cost, 0.0, stationarity, 0.0, mu});
    } else {
      report.history.back().stationarity = stationarity;
    }
    if (stationarity <= options_.gradient_tolerance * scale) {
      report.cost = cost;
      return finish(SolveStatus::kConverged, "projected gradient " + Num(stationarity) +
                                                 " <= gradient_tolerance * max(1, |J|)");
    }
    if (iteration > options_.max_iterations) break;
    report.iterations = iteration;

    // ---- backward pass, with μ raised until every Q_uu (and W_θθ) is positive definite ----
    bool backward_ok = false;
    while (!backward_ok) {
      phase = Clock::now();
      backward_ok = true;
      w.expected_linear = w.expected_quadratic = 0.0;
      // V_T over y = (x, θ): Φ's gradient and Hessian restricted to the optimised parameters.
      w.Vy.head(nx) = w.terminal_grad.head(nx);
      w.Vy.tail(npo) = w.terminal_grad.segment(nx, npo);
      w.Vyy.topLeftCorner(nx, nx) = w.terminal_hess.topLeftCorner(nx, nx);
      w.Vyy.topRightCorner(nx, npo) = w.terminal_hess.block(0, nx, nx, npo);
      w.Vyy.bottomLeftCorner(npo, nx) = w.terminal_hess.block(nx, 0, npo, nx);
      w.Vyy.bottomRightCorner(npo, npo) = w.terminal_hess.block(nx, nx, npo, npo);
      for (int t = T - 1; t >= 0 && backward_ok; --t) {
        const auto Fz = w.jac[t].leftCols(nzo);
        // Q expansion (see the header).
        w.Qz = w.cost_grad[t].head(nzo);
        w.Qz.noalias() += Fz.transpose() * w.Vy.head(nx);
        w.Qz.tail(npo) += w.Vy.tail(npo);
        w.P.noalias() = w.Vyy.topLeftCorner(nx, nx) * Fz;
        w.Qzz = w.cost_hess[t].topLeftCorner(nzo, nzo);
        w.Qzz.noalias() += Fz.transpose() * w.P;
        if (npo > 0) {
          w.Qzz.rightCols(npo).noalias() += Fz.transpose() * w.Vyy.topRightCorner(nx, npo);
          w.Qzz.bottomRows(npo).noalias() += w.Vyy.bottomLeftCorner(npo, nx) * Fz;
          w.Qzz.bottomRightCorner(npo, npo) += w.Vyy.bottomRightCorner(npo, npo);
        }
        if (use_dynamics_hessian) {
          const Clock::time_point hess_start = Clock::now();
          p.dynamics(t).WeightedHessian(w.X.col(t), w.U.col(t), w.theta, w.Vy.head(nx), w.dyn_hess);
          w.Qzz += w.dyn_hess.topLeftCorner(nzo, nzo);
          report.timing.derivatives_s += Seconds(hess_start);
        }
        // Blocks over y = (x, θ) and u.
        w.Qy.head(nx) = w.Qz.head(nx);
        w.Qy.tail(npo) = w.Qz.tail(npo);
        w.Qyy.topLeftCorner(nx, nx) = w.Qzz.topLeftCorner(nx, nx);
        w.Qyy.topRightCorner(nx, npo) = w.Qzz.topRightCorner(nx, npo);
        w.Qyy.bottomLeftCorner(npo, nx) = w.Qzz.bottomLeftCorner(npo, nx);
        w.Qyy.bottomRightCorner(npo, npo) = w.Qzz.bottomRightCorner(npo, npo);
        w.Quy.leftCols(nx) = w.Qzz.block(nx, 0, nu, nx);
        w.Quy.rightCols(npo) = w.Qzz.block(nx, nx + nu, nu, npo);
        const auto Quu = w.Qzz.block(nx, nx, nu, nu);
        const auto Qu = w.Qz.segment(nx, nu);

        // Gains: k from the box QP, K and M on its free set.
        w.Quu_reg = Quu;
        w.Quu_reg.diagonal().array() += mu;
        const Bounds& b = p.control_bounds(t);
        w.lower = b.lower - w.U.col(t);
        w.upper = b.upper - w.U.col(t);
        if (!w.control_qp.Solve(w.Quu_reg, Qu, w.lower, w.upper, w.k[t])) {
          backward_ok = false;
          break;
        }
        w.Ky.setZero();
        const auto& free = w.control_qp.free_indices();
        if (w.control_qp.all_free()) {
          w.Ky.noalias() = -w.control_qp.free_factor().solve(w.Quy);
        } else if (!free.empty()) {
          const int nf = static_cast<int>(free.size());
          w.rhs.resize(nf, ny);
          for (int i = 0; i < nf; ++i) w.rhs.row(i) = w.Quy.row(free[i]);
          w.control_qp.free_factor().solveInPlace(w.rhs);
          for (int i = 0; i < nf; ++i) w.Ky.row(free[i]) = -w.rhs.row(i);
        }
        w.K[t] = w.Ky.leftCols(nx);
        w.M[t] = w.Ky.rightCols(npo);
        w.expected_linear += w.k[t].dot(Qu);
        w.expected_quadratic += 0.5 * w.k[t].dot(Quu * w.k[t]);

        // Value update over y.
        w.QuuKy.noalias() = Quu * w.Ky;
        w.Vy = w.Qy;
        w.Vy.noalias() += w.QuuKy.transpose() * w.k[t];
        w.Vy.noalias() += w.Ky.transpose() * Qu;
        w.Vy.noalias() += w.Quy.transpose() * w.k[t];
        w.Vyy = w.Qyy;
        w.Vyy.noalias() += w.Ky.transpose() * w.QuuKy;
        w.Vyy.noalias() += w.Ky.transpose() * w.Quy;
        w.Vyy.noalias() += w.Quy.transpose() * w.Ky;
        w.Vyy = 0.5 * (w.Vyy + w.Vyy.transpose()).eval();
      }
      // Parameter step at t = 0 on W(θ) = V_0(x_0(θ), θ).
      if (backward_ok && npo > 0) {
        w.W_theta = w.Vy.tail(npo);
        w.W_thetatheta = w.Vyy.bottomRightCorner(npo, npo);
        if (p.has_parametric_initial_state()) {
          p.initial_state_model().Jacobian(w.theta, w.f, w.x0_jac);
          const auto X0p = w.x0_jac.leftCols(npo);
          w.W_theta.noalias() += X0p.transpose() * w.Vy.head(nx);
          w.P.leftCols(npo).noalias() = w.Vyy.topLeftCorner(nx, nx) * X0p;
          w.W_thetatheta.noalias() += X0p.transpose() * w.P.leftCols(npo);
          w.W_thetatheta.noalias() += X0p.transpose() * w.Vyy.topRightCorner(nx, npo);
          w.W_thetatheta.noalias() += w.Vyy.bottomLeftCorner(npo, nx) * X0p;
          if (use_dynamics_hessian) {
            p.initial_state_model().WeightedHessian(w.theta, w.Vy.head(nx), w.x0_hess);
            w.W_thetatheta += w.x0_hess.topLeftCorner(npo, npo);
          }
        }
        w.theta_reg = w.W_thetatheta;
        w.theta_reg.diagonal().array() += mu;
        w.lower = p.theta_bounds().lower.head(npo) - w.theta.head(npo);
        w.upper = p.theta_bounds().upper.head(npo) - w.theta.head(npo);
        if (!w.theta_qp.Solve(w.theta_reg, w.W_theta, w.lower, w.upper, w.m)) {
          backward_ok = false;
        } else {
          w.expected_linear += w.m.dot(w.W_theta);
          w.expected_quadratic += 0.5 * w.m.dot(w.W_thetatheta * w.m);
        }
      }
      report.timing.backward_s += Seconds(phase);
      if (!backward_ok) {
        mu = std::max(mu * options_.regularization_factor, options_.min_regularization);
        if (mu > options_.max_regularization) {
          report.cost = cost;
          return finish(SolveStatus::kNumericalFailure,
                        "Q_uu or V_theta_theta not positive definite even with regularization " +
                            Num(mu));
        }
        for (int t = 0; t < T; ++t) w.k[t].setZero();
      }
    }

    // ---- stop when the model predicts no decrease above round-off (the cost is flat to
    // machine precision): acceptable if the gradient is within √tolerance, else a failure ----
    const double predicted = -(w.expected_linear + w.expected_quadratic);
    if (predicted <= 100.0 * std::numeric_limits<double>::epsilon() * scale) {
      report.cost = cost;
      const std::string detail = "predicted decrease " + Num(predicted) +
                                 " is below round-off of J; projected gradient " + Num(stationarity);
      if (stationarity <= std::sqrt(options_.gradient_tolerance) * scale) {
        return finish(SolveStatus::kConverged, "acceptable: " + detail);
      }
      return finish(SolveStatus::kNumericalFailure, detail);
    }

    // ---- forward pass with backtracking line search on ε ----
    phase = Clock::now();
    double step = 1.0, new_cost = kInf;
    bool accepted = false;
    for (int trial = 0; trial < options_.max_line_search_steps; ++trial, step *= 0.5) {
      w.theta_trial = w.theta;
      w.theta_trial.head(npo) += step * w.m;
      w.theta_trial = w.theta_trial.cwiseMax(p.theta_bounds().lower).cwiseMin(p.theta_bounds().upper);
      w.dtheta = w.theta_trial.head(npo) - w.theta.head(npo);
      p.InitialState(w.theta_trial, w.X_trial.col(0));
      bool finite = w.X_trial.col(0).allFinite();
      new_cost = 0.0;
      for (int t = 0; t < T && finite; ++t) {
        w.dx = w.X_trial.col(t) - w.X.col(t);
        auto u = w.U_trial.col(t);
        u = w.U.col(t) + step * w.k[t];
        u.noalias() += w.K[t] * w.dx;
        u.noalias() += w.M[t] * w.dtheta;
        const Bounds& b = p.control_bounds(t);
        u = u.cwiseMax(b.lower).cwiseMin(b.upper);
        new_cost += p.stage_cost(t).Evaluate(w.X_trial.col(t), u, w.theta_trial);
        p.dynamics(t).Evaluate(w.X_trial.col(t), u, w.theta_trial, w.X_trial.col(t + 1));
        finite = w.X_trial.col(t + 1).allFinite();
      }
      if (!finite) continue;
      new_cost += p.terminal_cost().Evaluate(w.X_trial.col(T), Vector(), w.theta_trial);
      if (!std::isfinite(new_cost)) continue;
      const double expected = step * w.expected_linear + step * step * w.expected_quadratic;
      const double actual = new_cost - cost;
      if (expected < 0.0 ? actual <= options_.armijo * expected : actual < 0.0) {
        accepted = true;
        break;
      }
    }
    report.timing.forward_s += Seconds(phase);

    if (accepted) {
      const double change = cost - new_cost;
      w.X.swap(w.X_trial);
      w.U.swap(w.U_trial);
      w.theta.swap(w.theta_trial);
      cost = new_cost;
      report.cost = cost;
      mu = mu / options_.regularization_factor;
      if (mu < options_.min_regularization) mu = 0.0;
      report.history.push_back({iteration, Seconds(start), cost, 0.0, 0.0, step, mu});
      if (options_.verbose) {
        std::fprintf(stderr, "%s it %4d cost %.10e step %.3g reg %.1e\n", report.solver.c_str(), iteration, cost, step,
                     mu);
      }
      if (step == 1.0 && change < options_.cost_tolerance * std::max(1.0, std::abs(cost))) {
        return finish(SolveStatus::kConverged, "relative cost change below cost_tolerance after a full step");
      }
    } else {
      report.history.push_back({iteration, Seconds(start), cost, 0.0, 0.0, 0.0, mu});
      mu = std::max(mu * options_.regularization_factor, options_.min_regularization);
      if (mu > options_.max_regularization) {
        return finish(SolveStatus::kNumericalFailure, "line search found no decrease even with regularization " +
                                                          Num(mu));
      }
    }
  }
  report.cost = cost;
  return finish(SolveStatus::kMaxIterations, "reached max_iterations = " + std::to_string(options_.max_iterations));
}

}  // namespace ocp
