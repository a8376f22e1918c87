// DynamicsModel: the discrete map x⁺ = F(x, u; θ) of one stage and its derivatives.
//
// This is the runtime interface every form and solver uses. Implementations:
//  - AutoDiffDynamics<Map> (autodiff.h): a templated model, exact first and second derivatives;
//  - FiniteDifferenceDynamics (finite_difference.h): any model that can only be evaluated
//    (black-box, e.g. a physics engine), derivatives by central differences.
// Models are immutable after construction and safe to call from several threads at once.
// Derivatives are taken with respect to z = (x, u, θ), n = nx + nu + np, in that order.
#pragma once

#include "ocp/types.h"

namespace ocp {

// Where a model's derivatives come from (reported by solvers, since it changes what a
// benchmark row means).
enum class DerivativeSource {
  kAutomatic,         // exact, forward-mode automatic differentiation of templated code
  kFiniteDifference,  // central finite differences of function values
  kAnalytic,          // hand-written by the model author
};
std::string DerivativeSourceName(DerivativeSource source);

class DynamicsModel {
 public:
  DynamicsModel(int nx, int nu, int np);
  virtual ~DynamicsModel() = default;

  int nx() const { return nx_; }
  int nu() const { return nu_; }
  int np() const { return np_; }
  // Size of z = (x, u, θ).
  int nz() const { return nx_ + nu_ + np_; }

  // x_next = F(x, u; θ).
  virtual void Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                        VectorRef x_next) const = 0;
  // x_next = F(x, u; θ) and jacobian = ∂F/∂(x, u, θ) = [F_x F_u F_θ], nx × nz.
  virtual void Jacobian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                        VectorRef x_next, MatrixRef jacobian) const = 0;
  // hessian = Σ_i λ_i ∇²_z F_i, nz × nz, symmetric: the contraction V'_x·F_zz that full DDP
  // and the Lagrangian Hessian of the transcription need.
  virtual void WeightedHessian(const ConstVectorRef& x, const ConstVectorRef& u,
                               const ConstVectorRef& p, const ConstVectorRef& lambda,
                               MatrixRef hessian) const = 0;
  // x_next, jacobian (as Jacobian) and every output's Hessian at once: hessians is (nx·nz) × nz,
  // rows [i·nz, (i+1)·nz) hold ∇²_z F_i. Solvers that contract with several λ at one point (DDP
  // retrying with more regularisation) evaluate this once. The default calls Jacobian and
  // WeightedHessian with unit vectors; AutoDiffDynamics does it in one pass.
  virtual void SecondOrderDerivatives(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                      VectorRef x_next, MatrixRef jacobian, MatrixRef hessians) const;
  // The same over w = (x, u) only, θ held fixed (DDP, iLQR): jacobian is nx × (nx + nu), hessian
  // (nx + nu)². Defaults take the leading block of the full derivatives (in per-thread scratch);
  // AutoDiffDynamics differentiates in nx + nu directions instead of nz.
  virtual void JacobianWrtStateControl(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                       VectorRef x_next, MatrixRef jacobian) const;
  virtual void WeightedHessianWrtStateControl(const ConstVectorRef& x, const ConstVectorRef& u,
                                              const ConstVectorRef& p, const ConstVectorRef& lambda,
                                              MatrixRef hessian) const;
  // The parameter columns of WeightedHessian, nz × np: Σ_i λ_i ∂²F_i/∂z∂θ (a Gauss-Newton pass
  // that keeps the parameters' curvature, PddpOptions::theta_curvature). The default takes them
  // from WeightedHessian; AutoDiffDynamics differentiates in the np parameter directions alone.
  virtual void WeightedHessianParameterColumns(const ConstVectorRef& x, const ConstVectorRef& u,
                                               const ConstVectorRef& p, const ConstVectorRef& lambda,
                                               MatrixRef columns) const;
  // An independent computation of the second derivatives above, for tests and benchmarks
  // (AutoDiff models: dense forward second-order jets, the engine before the tape). Returns false
  // (and writes nothing) for a model that has none.
  virtual bool WeightedHessianReference(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                        const ConstVectorRef& lambda, MatrixRef hessian) const {
    (void)x, (void)u, (void)p, (void)lambda, (void)hessian;
    return false;
  }
  // The same stage's continuous dynamics integrated with `refinement` (≥ 1) times as many steps
  // of its integrator, u and θ held over the stage: the reference of the integration-error check
  // (integration_error.h). False, and nothing written, for a model that is not a discretised
  // continuous one (a discrete map, a physics engine's step).
  virtual bool EvaluateRefined(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                               int refinement, VectorRef x_next) const {
    (void)x, (void)u, (void)p, (void)refinement, (void)x_next;
    return false;
  }
  // False for models without second derivatives (solvers then use Gauss-Newton).
  virtual bool HasSecondDerivatives() const { return true; }
  virtual DerivativeSource derivative_source() const = 0;

 private:
  int nx_, nu_, np_;
};

}  // namespace ocp
