#include "augmented_costs.h"

#include <cmath>

namespace ocp::al {
namespace {

// One PHR term (1/2ρ)(max(0, μ + ρg)² − μ²) of an inequality g ≤ 0: value and dP/dg, d²P/dg².
struct PhrTerm {
  double value, slope, curvature;
};
PhrTerm Phr(double g, double mu, double rho) {
  const double shifted = mu + rho * g;
  if (shifted <= 0.0) return {-mu * mu / (2.0 * rho), 0.0, 0.0};
  return {(shifted * shifted - mu * mu) / (2.0 * rho), shifted, rho};
}

// Σ_i P(g_i) for inequalities g ≤ 0 with multipliers mu; fills each term's slope and curvature.
double PhrTerms(const Vector& g, const ConstVectorRef& mu, double rho, Vector& slopes, Vector& curvatures) {
  double value = 0.0;
  for (int i = 0; i < g.size(); ++i) {
    const PhrTerm term = Phr(g[i], mu[i], rho);
    value += term.value;
    slopes[i] = term.slope;
    curvatures[i] = term.curvature;
  }
  return value;
}

// Adds the PHR terms of the bounds on x_t (the first nx entries of z) to the value and, if given,
// the gradient and Hessian.
double AddStateBoundTerms(const Bounds& bounds, const MultiplierState& s, int t, const ConstVectorRef& x,
                          double* gradient, MatrixRef* hessian) {
  double value = 0.0;
  for (int i = 0; i < x.size(); ++i) {
    if (std::isfinite(bounds.upper[i])) {
      const PhrTerm term = Phr(x[i] - bounds.upper[i], s.mu_upper(i, t), s.rho);
      value += term.value;
      if (gradient) gradient[i] += term.slope;
      if (hessian) (*hessian)(i, i) += term.curvature;
    }
    if (std::isfinite(bounds.lower[i])) {
      const PhrTerm term = Phr(bounds.lower[i] - x[i], s.mu_lower(i, t), s.rho);
      value += term.value;
      if (gradient) gradient[i] -= term.slope;
      if (hessian) (*hessian)(i, i) += term.curvature;
    }
  }
  return value;
}

// ℓ_t plus the bound terms of x_t and the PHR terms of the path inequalities g_t ≤ 0:
//   Σ_i P(g_i),  gradient Σ P'(g_i) ∇g_i,  Hessian Σ P''(g_i) ∇g_i ∇g_iᵀ + Σ P'(g_i) ∇²g_i.
// Holds scratch for g and its derivatives: one solver at a time.
class AugmentedStageCost final : public CostModel {
 public:
  AugmentedStageCost(std::shared_ptr<const CostModel> base, Bounds bounds, std::shared_ptr<const ConstraintModel> path,
                     int path_offset, std::shared_ptr<const MultiplierState> state, int t)
      : CostModel(base->nx(), base->nu(), base->np()),
        base_(std::move(base)),
        bounds_(std::move(bounds)),
        path_(std::move(path)),
        path_offset_(path_offset),
        state_(std::move(state)),
        t_(t) {
    const int ng = path_ ? path_->nc() : 0;
    g_.resize(ng);
    slopes_.resize(ng);
    curvatures_.resize(ng);
    jacobian_.resize(ng, nz());
    path_hessian_.resize(nz(), nz());
  }
  double Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p) const override {
    double value = base_->Evaluate(x, u, p) + AddStateBoundTerms(bounds_, *state_, t_, x, nullptr, nullptr);
    if (path_) {
      path_->Evaluate(x, u, p, g_);
      value += PathTerms();
    }
    return value;
  }
  double Gradient(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                  VectorRef gradient) const override {
    double value =
        base_->Gradient(x, u, p, gradient) + AddStateBoundTerms(bounds_, *state_, t_, x, gradient.data(), nullptr);
    if (path_) {
      path_->Jacobian(x, u, p, g_, jacobian_);
      value += PathTerms();
      gradient.noalias() += jacobian_.transpose() * slopes_;
    }
    return value;
  }
  double GradientAndHessian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                            VectorRef gradient, MatrixRef hessian) const override {
    double value = base_->GradientAndHessian(x, u, p, gradient, hessian) +
                   AddStateBoundTerms(bounds_, *state_, t_, x, gradient.data(), &hessian);
    if (path_) {
      path_->Jacobian(x, u, p, g_, jacobian_);
      value += PathTerms();
      gradient.noalias() += jacobian_.transpose() * slopes_;
      hessian.noalias() += jacobian_.transpose() * curvatures_.asDiagonal() * jacobian_;
      path_->WeightedHessian(x, u, p, slopes_, path_hessian_);
      hessian += path_hessian_;
    }
    return value;
  }
  DerivativeSource derivative_source() const override { return base_->derivative_source(); }

 private:
  // Σ P(g_i) at the g_ just evaluated; fills slopes_ and curvatures_.
  double PathTerms() const {
    return PhrTerms(g_, state_->mu_path.segment(path_offset_, g_.size()), state_->rho, slopes_, curvatures_);
  }
  std::shared_ptr<const CostModel> base_;
  Bounds bounds_;
  std::shared_ptr<const ConstraintModel> path_;
  int path_offset_;
  std::shared_ptr<const MultiplierState> state_;
  int t_;
  mutable Vector g_, slopes_, curvatures_;
  mutable Matrix jacobian_, path_hessian_;
};

// Φ plus λᵀc + ½ρ‖c‖², the bound terms of x_T and the PHR terms of h(x_T; θ) ≤ 0. Holds scratch
// for c, h and their derivatives, so one instance serves one solver at a time (the inner problem
// is private to one Solve).
class AugmentedTerminalCost final : public CostModel {
 public:
  AugmentedTerminalCost(std::shared_ptr<const CostModel> base, std::shared_ptr<const ConstraintModel> constraint,
                        std::shared_ptr<const ConstraintModel> inequality, Bounds bounds,
                        std::shared_ptr<const MultiplierState> state, int horizon)
      : CostModel(base->nx(), 0, base->np()),
        base_(std::move(base)),
        constraint_(std::move(constraint)),
        inequality_(std::move(inequality)),
        bounds_(std::move(bounds)),
        state_(std::move(state)),
        horizon_(horizon) {
    const int nc = constraint_ ? constraint_->nc() : 0, nh = inequality_ ? inequality_->nc() : 0;
    c_.resize(nc);
    weights_.resize(nc);
    jacobian_.resize(nc, nz());
    constraint_hessian_.resize(nz(), nz());
    h_.resize(nh);
    slopes_.resize(nh);
    curvatures_.resize(nh);
    h_jacobian_.resize(nh, nz());
  }
  double Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p) const override {
    double value = base_->Evaluate(x, u, p) + AddStateBoundTerms(bounds_, *state_, horizon_, x, nullptr, nullptr);
    if (constraint_) {
      constraint_->Evaluate(x, u, p, c_);
      value += state_->lambda.dot(c_) + 0.5 * state_->rho * c_.squaredNorm();
    }
    if (inequality_) {
      inequality_->Evaluate(x, u, p, h_);
      value += InequalityTerms();
    }
    return value;
  }
  double Gradient(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                  VectorRef gradient) const override {
    double value =
        base_->Gradient(x, u, p, gradient) + AddStateBoundTerms(bounds_, *state_, horizon_, x, gradient.data(), nullptr);
    if (constraint_) {
      constraint_->Jacobian(x, u, p, c_, jacobian_);
      weights_ = state_->lambda + state_->rho * c_;
      value += state_->lambda.dot(c_) + 0.5 * state_->rho * c_.squaredNorm();
      gradient.noalias() += jacobian_.transpose() * weights_;
    }
    if (inequality_) {
      inequality_->Jacobian(x, u, p, h_, h_jacobian_);
      value += InequalityTerms();
      gradient.noalias() += h_jacobian_.transpose() * slopes_;
    }
    return value;
  }
  double GradientAndHessian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                            VectorRef gradient, MatrixRef hessian) const override {
    double value = base_->GradientAndHessian(x, u, p, gradient, hessian) +
                   AddStateBoundTerms(bounds_, *state_, horizon_, x, gradient.data(), &hessian);
    if (constraint_) {
      constraint_->Jacobian(x, u, p, c_, jacobian_);
      weights_ = state_->lambda + state_->rho * c_;
      value += state_->lambda.dot(c_) + 0.5 * state_->rho * c_.squaredNorm();
      gradient.noalias() += jacobian_.transpose() * weights_;
      hessian.noalias() += state_->rho * jacobian_.transpose() * jacobian_;
      constraint_->WeightedHessian(x, u, p, weights_, constraint_hessian_);
      hessian += constraint_hessian_;
    }
    if (inequality_) {
      inequality_->Jacobian(x, u, p, h_, h_jacobian_);
      value += InequalityTerms();
      gradient.noalias() += h_jacobian_.transpose() * slopes_;
      hessian.noalias() += h_jacobian_.transpose() * curvatures_.asDiagonal() * h_jacobian_;
      inequality_->WeightedHessian(x, u, p, slopes_, constraint_hessian_);
      hessian += constraint_hessian_;
    }
    return value;
  }
  DerivativeSource derivative_source() const override { return base_->derivative_source(); }

 private:
  // Σ P(h_i) at the h_ just evaluated; fills slopes_ and curvatures_.
  double InequalityTerms() const { return PhrTerms(h_, state_->mu_terminal, state_->rho, slopes_, curvatures_); }
  std::shared_ptr<const CostModel> base_;
  std::shared_ptr<const ConstraintModel> constraint_, inequality_;
  Bounds bounds_;
  std::shared_ptr<const MultiplierState> state_;
  int horizon_;
  mutable Vector c_, weights_, h_, slopes_, curvatures_;
  mutable Matrix jacobian_, constraint_hessian_, h_jacobian_;
};

}  // namespace

MultiplierState MultiplierState::Zero(const Problem& problem, double rho) {
  MultiplierState s;
  s.lambda = Vector::Zero(problem.num_terminal_constraints());
  s.mu_lower = Matrix::Zero(problem.nx(), problem.horizon() + 1);
  s.mu_upper = Matrix::Zero(problem.nx(), problem.horizon() + 1);
  s.mu_path = Vector::Zero(problem.total_path_constraints());
  s.mu_terminal = Vector::Zero(problem.num_terminal_inequalities());
  s.rho = rho;
  return s;
}

Violations MeasureViolations(const Problem& p, const Matrix& X, const Matrix& U, const ConstVectorRef& theta,
                             Vector& c) {
  Violations v;
  const int T = p.horizon();
  c.resize(p.num_terminal_constraints());
  if (p.has_terminal_constraint()) {
    p.terminal_constraint().Evaluate(X.col(T), Vector(), theta, c);
    v.equality = c.lpNorm<Eigen::Infinity>();
  }
  Vector g;
  for (int t = 0; t < T; ++t) {
    v.bounds = std::max(v.bounds, p.state_bounds(t + 1).Violation(X.col(t + 1)));
    if (const ConstraintModel* path = p.path_constraint(t)) {
      g.resize(path->nc());
      path->Evaluate(X.col(t), U.col(t), theta, g);
      v.path = std::max(v.path, g.maxCoeff());
    }
  }
  if (const ConstraintModel* h = p.terminal_inequality()) {
    g.resize(h->nc());
    h->Evaluate(X.col(T), Vector(), theta, g);
    v.path = std::max(v.path, g.maxCoeff());
  }
  return v;
}

void UpdateMultipliers(const Problem& p, const Matrix& X, const Matrix& U, const ConstVectorRef& theta,
                       const Vector& terminal_values, MultiplierState& s) {
  const int T = p.horizon(), nx = p.nx();
  Vector g;
  s.lambda += s.rho * terminal_values;
  for (int t = 1; t <= T; ++t) {
    const Bounds& b = p.state_bounds(t);
    for (int i = 0; i < nx; ++i) {
      if (std::isfinite(b.upper[i])) s.mu_upper(i, t) = std::max(0.0, s.mu_upper(i, t) + s.rho * (X(i, t) - b.upper[i]));
      if (std::isfinite(b.lower[i])) s.mu_lower(i, t) = std::max(0.0, s.mu_lower(i, t) + s.rho * (b.lower[i] - X(i, t)));
    }
  }
  for (int t = 0, offset = 0; t < T; offset += p.num_path_constraints(t), ++t) {
    const ConstraintModel* path = p.path_constraint(t);
    if (!path) continue;
    g.resize(path->nc());
    path->Evaluate(X.col(t), U.col(t), theta, g);
    auto mu = s.mu_path.segment(offset, path->nc());
    mu = (mu + s.rho * g).cwiseMax(0.0);
  }
  if (const ConstraintModel* h = p.terminal_inequality()) {
    g.resize(h->nc());
    h->Evaluate(X.col(T), Vector(), theta, g);
    s.mu_terminal = (s.mu_terminal + s.rho * g).cwiseMax(0.0);
  }
}

Problem MakeAugmentedProblem(const Problem& problem, std::shared_ptr<const MultiplierState> multipliers) {
  const int T = problem.horizon();
  ProblemDefinition def = problem.definition();
  for (int t = 0, path_offset = 0; t < T; path_offset += problem.num_path_constraints(t), ++t) {
    // x_0 is given (or x_0(θ)); the bounds apply to x_1..x_T.
    const Bounds bounds = t == 0 ? Bounds::Unbounded(problem.nx()) : problem.state_bounds(t);
    Stage& stage = def.stages[t];
    stage.cost = std::make_shared<AugmentedStageCost>(stage.cost, bounds, stage.path_constraint, path_offset,
                                                      multipliers, t);
    stage.path_constraint = nullptr;
  }
  def.terminal_cost = std::make_shared<AugmentedTerminalCost>(
      def.terminal_cost, def.terminal_constraint, def.terminal_inequality, problem.state_bounds(T), multipliers, T);
  def.terminal_constraint = nullptr;
  def.terminal_inequality = nullptr;
  def.state_bounds = Bounds{};
  def.stage_state_bounds.clear();
  return Problem(std::move(def));
}

}  // namespace ocp::al
