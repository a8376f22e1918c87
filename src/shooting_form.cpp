#include "ocp/shooting_form.h"

#include <cmath>
#include <limits>

namespace ocp {
namespace {
// NaN if any entry of z or g is not finite: a NaN or infinite derivative must not vanish in
// the projection (or in std::max) and pass as stationarity 0.
double ProjectedStepNorm(const ConstVectorRef& z, const ConstVectorRef& g, const Bounds& b) {
  double worst = 0.0;
  for (int i = 0; i < z.size(); ++i) {
    if (!std::isfinite(z[i]) || !std::isfinite(g[i])) return std::numeric_limits<double>::quiet_NaN();
    const double projected = std::min(std::max(z[i] - g[i], b.lower[i]), b.upper[i]);
    worst = std::max(worst, std::abs(z[i] - projected));
  }
  return worst;
}
}  // namespace

bool ShootingForm::Rollout(const Matrix& U, const ConstVectorRef& theta, Matrix& X) const {
  const int T = problem_.horizon();
  X.resize(problem_.nx(), T + 1);
  problem_.InitialState(theta, X.col(0));
  if (!X.col(0).allFinite()) return false;
  for (int t = 0; t < T; ++t) {
    problem_.dynamics(t).Evaluate(X.col(t), U.col(t), theta, X.col(t + 1));
    if (!X.col(t + 1).allFinite()) return false;
  }
  return true;
}

double ShootingForm::Cost(const Matrix& X, const Matrix& U, const ConstVectorRef& theta) const {
  double cost = 0.0;
  for (int t = 0; t < problem_.horizon(); ++t) cost += problem_.stage_cost(t).Evaluate(X.col(t), U.col(t), theta);
  return cost + problem_.terminal_cost().Evaluate(X.col(problem_.horizon()), Vector(), theta);
}

double ShootingForm::ReducedGradient(const Matrix& U, const ConstVectorRef& theta, Matrix& grad_U,
                                     Vector& grad_theta) const {
  const int T = problem_.horizon(), nx = problem_.nx(), nu = problem_.nu(), np = problem_.np();
  Matrix X;
  if (!Rollout(U, theta, X)) return std::numeric_limits<double>::quiet_NaN();
  grad_U.resize(nu, T);
  grad_theta.resize(np);
  Vector lambda(nx), g_terminal(nx + np), g(nx + nu + np), f(nx);
  Matrix J(nx, nx + nu + np);
  double cost = problem_.terminal_cost().Gradient(X.col(T), Vector(), theta, g_terminal);
  lambda = g_terminal.head(nx);
  grad_theta = g_terminal.tail(np);
  for (int t = T - 1; t >= 0; --t) {
    cost += problem_.stage_cost(t).Gradient(X.col(t), U.col(t), theta, g);
    problem_.dynamics(t).Jacobian(X.col(t), U.col(t), theta, f, J);
    g.noalias() += J.transpose() * lambda;  // (ℓ_x, ℓ_u, ℓ_θ) + [F_x F_u F_θ]ᵀ λ_{t+1}
    grad_U.col(t) = g.segment(nx, nu);
    grad_theta += g.tail(np);
    lambda = g.head(nx);
  }
  if (problem_.has_parametric_initial_state()) {
    Vector x0(nx);
    Matrix X0p(nx, np);
    problem_.initial_state_model().Jacobian(theta, x0, X0p);
    grad_theta.noalias() += X0p.transpose() * lambda;
  }
  return cost;
}

double ShootingForm::ProjectedGradientNorm(const Matrix& U, const ConstVectorRef& theta, const Matrix& grad_U,
                                           const ConstVectorRef& grad_theta, bool include_theta) const {
  double worst = 0.0;
  for (int t = 0; t < problem_.horizon(); ++t) {
    const double norm = ProjectedStepNorm(U.col(t), grad_U.col(t), problem_.control_bounds(t));
    if (std::isnan(norm)) return norm;
    worst = std::max(worst, norm);
  }
  if (include_theta) {
    const double norm = ProjectedStepNorm(theta, grad_theta, problem_.theta_bounds());
    if (std::isnan(norm)) return norm;
    worst = std::max(worst, norm);
  }
  return worst;
}

double ShootingForm::InequalityViolation(const Matrix& X, const Matrix& U, const ConstVectorRef& theta) const {
  double worst = problem_.theta_bounds().Violation(theta);
  Vector g;
  for (int t = 0; t < problem_.horizon(); ++t) {
    worst = std::max(worst, problem_.control_bounds(t).Violation(U.col(t)));
    worst = std::max(worst, problem_.state_bounds(t + 1).Violation(X.col(t + 1)));
    if (const ConstraintModel* path = problem_.path_constraint(t)) {
      g.resize(path->nc());
      path->Evaluate(X.col(t), U.col(t), theta, g);
      worst = std::max(worst, g.maxCoeff());
    }
  }
  if (const ConstraintModel* h = problem_.terminal_inequality()) {
    g.resize(h->nc());
    h->Evaluate(X.col(problem_.horizon()), Vector(), theta, g);
    worst = std::max(worst, g.maxCoeff());
  }
  return worst;
}

}  // namespace ocp
