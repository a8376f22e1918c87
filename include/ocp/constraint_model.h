// ConstraintModel: a vector function c(x; θ) ∈ R^nc of the terminal state and the parameters,
// used as the terminal equality constraint c(x_T; θ) = 0. Derivatives are with respect to
// z = (x, θ). Immutable, thread-safe. (Path constraints g(x, u; θ) ≤ 0 come with the
// augmented-Lagrangian issue.)
#pragma once

#include "ocp/dynamics_model.h"

namespace ocp {

class ConstraintModel {
 public:
  ConstraintModel(int nc, int nx, int np);
  virtual ~ConstraintModel() = default;

  int nc() const { return nc_; }
  int nx() const { return nx_; }
  int np() const { return np_; }
  int nz() const { return nx_ + np_; }

  // value = c(x; θ), size nc.
  virtual void Evaluate(const ConstVectorRef& x, const ConstVectorRef& p, VectorRef value) const = 0;
  // value and jacobian = ∂c/∂(x, θ), nc × nz.
  virtual void Jacobian(const ConstVectorRef& x, const ConstVectorRef& p, VectorRef value, MatrixRef jacobian) const = 0;
  // hessian = Σ_i λ_i ∇²_z c_i, nz × nz.
  virtual void WeightedHessian(const ConstVectorRef& x, const ConstVectorRef& p, const ConstVectorRef& lambda,
                               MatrixRef hessian) const = 0;
  virtual DerivativeSource derivative_source() const = 0;

 private:
  int nc_, nx_, np_;
};

}  // namespace ocp
