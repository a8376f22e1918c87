// ShootingForm: the problem seen as a function of the controls and parameters only,
// J(U, θ) = Σ ℓ_t(x_t, u_t; θ) + Φ(x_T; θ) with x_{t+1} = F_t(x_t, u_t; θ), x_0 = x_0(θ).
// Used by the DDP family (rollouts), by reduced-space NLP baselines and by tests.
#pragma once

#include "ocp/problem.h"

namespace ocp {

class ShootingForm {
 public:
  explicit ShootingForm(Problem problem) : problem_(std::move(problem)) {}
  const Problem& problem() const { return problem_; }

  // Rolls U (nu × T) out from x_0(θ) into X (nx × (T+1), resized if needed). Returns false at the
  // first non-finite state (the rest of X is then undefined).
  bool Rollout(const Matrix& U, const ConstVectorRef& theta, Matrix& X) const;
  // Σ ℓ_t(x_t, u_t; θ) + Φ(x_T; θ) along a given trajectory.
  double Cost(const Matrix& X, const Matrix& U, const ConstVectorRef& theta) const;
  // J(U, θ) and its exact gradient by the adjoint recursion
  //   λ_T = Φ_x,  λ_t = ℓ_x + F_xᵀ λ_{t+1},  ∇_{u_t} J = ℓ_u + F_uᵀ λ_{t+1},
  //   ∇_θ J = Φ_θ + Σ (ℓ_θ + F_θᵀ λ_{t+1}) + (∂x_0/∂θ)ᵀ λ_0.
  // Returns NaN (gradients untouched) if the rollout diverges.
  double ReducedGradient(const Matrix& U, const ConstVectorRef& theta, Matrix& grad_U, Vector& grad_theta) const;
  // ‖z - P(z - ∇J)‖∞ over (U, θ) with P the projection on the bounds: the first-order
  // optimality measure of a box-constrained problem (0 exactly at a KKT point); NaN if an
  // entry of the iterate or the gradient is not finite.
  double ProjectedGradientNorm(const Matrix& U, const ConstVectorRef& theta, const Matrix& grad_U,
                               const ConstVectorRef& grad_theta, bool include_theta) const;
  // Largest violation of the inequalities: control, state (x_1..x_T) and parameter bounds and
  // the path and terminal inequalities max(0, g_t(x_t, u_t; θ)), max(0, h(x_T; θ)).
  double InequalityViolation(const Matrix& X, const Matrix& U, const ConstVectorRef& theta) const;

 private:
  Problem problem_;
};

}  // namespace ocp
