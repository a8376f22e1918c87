// InitialStateModel: the first state x_0 = x_0(θ) as a function of the parameters, used by
// estimation windows whose first state is an unknown. Problems with a fixed x_0 have none.
#pragma once

#include "ocp/dynamics_model.h"

namespace ocp {

class InitialStateModel {
 public:
  InitialStateModel(int nx, int np);
  virtual ~InitialStateModel() = default;

  int nx() const { return nx_; }
  int np() const { return np_; }

  // x0 = x_0(θ).
  virtual void Evaluate(const ConstVectorRef& p, VectorRef x0) const = 0;
  // x0 = x_0(θ) and jacobian = ∂x_0/∂θ (nx × np).
  virtual void Jacobian(const ConstVectorRef& p, VectorRef x0, MatrixRef jacobian) const = 0;
  // hessian = Σ_i λ_i ∇²_θ x_0,i (np × np).
  virtual void WeightedHessian(const ConstVectorRef& p, const ConstVectorRef& lambda,
                               MatrixRef hessian) const = 0;
  // An independent computation of WeightedHessian for tests (AutoDiff: dense forward
  // second-order jets). False (nothing written) if the model has none.
  virtual bool WeightedHessianReference(const ConstVectorRef& p, const ConstVectorRef& lambda,
                                        MatrixRef hessian) const {
    (void)p, (void)lambda, (void)hessian;
    return false;
  }
  virtual DerivativeSource derivative_source() const = 0;

 private:
  int nx_, np_;
};

}  // namespace ocp
