// ConstraintModel: a vector function c(x, u; θ) ∈ R^nc of one stage, used in two places:
//  - a path inequality g_t(x_t, u_t; θ) ≤ 0 of stage t (Stage::path_constraint), and
//  - with nu = 0 (an empty u), the terminal equality constraint c_T(x_T; θ) = 0.
// Derivatives are with respect to z = (x, u, θ) (terminal: z = (x, θ)), as for CostModel.
// Immutable, thread-safe.
#pragma once

#include "ocp/dynamics_model.h"

namespace ocp {

class ConstraintModel {
 public:
  ConstraintModel(int nc, int nx, int nu, int np);
  virtual ~ConstraintModel() = default;

  int nc() const { return nc_; }
  int nx() const { return nx_; }
  int nu() const { return nu_; }
  int np() const { return np_; }
  int nz() const { return nx_ + nu_ + np_; }

  // value = c(x, u; θ), size nc. A terminal constraint receives an empty u.
  virtual void Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                        VectorRef value) const = 0;
  // value and jacobian = ∂c/∂(x, u, θ), nc × nz.
  virtual void Jacobian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, VectorRef value,
                        MatrixRef jacobian) const = 0;
  // hessian = Σ_i λ_i ∇²_z c_i, nz × nz.
  virtual void WeightedHessian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                               const ConstVectorRef& lambda, MatrixRef hessian) const = 0;
  // An independent computation of WeightedHessian for tests and benchmarks (AutoDiff models:
  // dense forward second-order jets, the engine before the tape). False (nothing written) if none.
  virtual bool WeightedHessianReference(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                        const ConstVectorRef& lambda, MatrixRef hessian) const {
    (void)x, (void)u, (void)p, (void)lambda, (void)hessian;
    return false;
  }
  virtual DerivativeSource derivative_source() const = 0;

 private:
  int nc_, nx_, nu_, np_;
};

}  // namespace ocp
