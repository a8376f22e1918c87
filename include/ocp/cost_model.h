// CostModel: a scalar cost ℓ(x, u; θ) of one stage, or, with nu = 0, a terminal cost Φ(x; θ).
// Derivatives are with respect to z = (x, u, θ) (terminal: z = (x, θ)). Immutable, thread-safe.
#pragma once

#include "ocp/dynamics_model.h"

namespace ocp {

class CostModel {
 public:
  CostModel(int nx, int nu, int np);
  virtual ~CostModel() = default;

  int nx() const { return nx_; }
  int nu() const { return nu_; }
  int np() const { return np_; }
  int nz() const { return nx_ + nu_ + np_; }

  // ℓ(x, u; θ). A terminal cost receives an empty u.
  virtual double Evaluate(const ConstVectorRef& x, const ConstVectorRef& u,
                          const ConstVectorRef& p) const = 0;
  // Returns ℓ and writes gradient = ∇_z ℓ (size nz).
  virtual double Gradient(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                          VectorRef gradient) const = 0;
  // Returns ℓ and writes gradient = ∇_z ℓ and hessian = ∇²_z ℓ (nz × nz, symmetric).
  virtual double GradientAndHessian(const ConstVectorRef& x, const ConstVectorRef& u,
                                    const ConstVectorRef& p, VectorRef gradient,
                                    MatrixRef hessian) const = 0;
  // The same over w = (x, u) only (terminal: x), θ held fixed (DDP, iLQR). Defaults take the
  // leading block of the full derivatives; AutoDiff costs differentiate fewer directions.
  virtual double GradientWrtStateControl(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                         VectorRef gradient) const;
  virtual double GradientAndHessianWrtStateControl(const ConstVectorRef& x, const ConstVectorRef& u,
                                                   const ConstVectorRef& p, VectorRef gradient,
                                                   MatrixRef hessian) const;
  // An independent computation of the second derivatives above, for tests and benchmarks
  // (AutoDiff models: dense forward second-order jets, the engine before the tape). Returns false
  // (and writes nothing) for a model that has none.
  virtual bool GradientAndHessianReference(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                           VectorRef gradient, MatrixRef hessian) const {
    (void)x, (void)u, (void)p, (void)gradient, (void)hessian;
    return false;
  }
  // True if ∇²ℓ does not depend on the point (quadratic costs): solvers may compute it once
  // per stage and afterwards ask only for gradients.
  virtual bool HasConstantHessian() const { return false; }
  virtual DerivativeSource derivative_source() const = 0;

 private:
  int nx_, nu_, np_;
};

}  // namespace ocp
