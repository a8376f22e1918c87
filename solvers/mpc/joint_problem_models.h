// The models the adaptive MPC's joint PDDP problem is built from (adaptive_mpc.h, kJoint): one
// PDDP problem per control step whose parameters are θ' = (θ, x_{k−H}) and whose first H stages
// are the estimation window. Each wraps a model of (x, u; θ) as one of (x, u; θ'), the entries of
// θ' after θ ignored, or is a stage of its own (the reset onto a measured state).
#pragma once

#include <memory>

#include "ocp/cost_model.h"
#include "ocp/dynamics_model.h"

namespace ocp {

// x⁺ = F(x, u; θ'.head(np)): the wrapped model's derivatives, zero in the extra entries.
class PaddedDynamics final : public DynamicsModel {
 public:
  PaddedDynamics(std::shared_ptr<const DynamicsModel> base, int extra_parameters);
  void Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                VectorRef x_next) const override;
  void Jacobian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, VectorRef x_next,
                MatrixRef jacobian) const override;
  void WeightedHessian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                       const ConstVectorRef& lambda, MatrixRef hessian) const override;
  bool EvaluateRefined(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, int refinement,
                       VectorRef x_next) const override {
    return base_->EvaluateRefined(x, u, p.head(base_->np()), refinement, x_next);
  }
  bool HasSecondDerivatives() const override { return base_->HasSecondDerivatives(); }
  DerivativeSource derivative_source() const override { return base_->derivative_source(); }

 private:
  std::shared_ptr<const DynamicsModel> base_;
};

// x⁺ = target whatever (x, u, θ'): the joint problem's reset onto a measured state
// (AdaptiveMpcScenario::joint_plan_from_measurement).
class ResetDynamics final : public DynamicsModel {
 public:
  ResetDynamics(Vector target, int nu, int np);
  void Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                VectorRef x_next) const override;
  void Jacobian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, VectorRef x_next,
                MatrixRef jacobian) const override;
  void WeightedHessian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                       const ConstVectorRef& lambda, MatrixRef hessian) const override;
  DerivativeSource derivative_source() const override { return DerivativeSource::kAnalytic; }

 private:
  Vector target_;
};

// base(x, u; θ'.head(np_base)) (or 0) + ½‖W_x ∘ (x − x̄)‖² + ½ dᵀΠ d, d = θ'.head(np_base) − θ̄,
// Π = diag(W_θ²) + the optional information (an arrival cost's). An empty weight leaves its
// term out; nu = 0 for a terminal cost.
class AugmentedCost final : public CostModel {
 public:
  AugmentedCost(std::shared_ptr<const CostModel> base, int nx, int nu, int np_base, int np_total, Vector x_target,
                Vector x_weight, Vector theta_target, Vector theta_weight, const Matrix& theta_information = Matrix());
  double Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p) const override;
  double Gradient(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                  VectorRef gradient) const override;
  double GradientAndHessian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                            VectorRef gradient, MatrixRef hessian) const override;
  DerivativeSource derivative_source() const override;

 private:
  std::shared_ptr<const CostModel> base_;
  int q_;
  Vector xt_, wx_, tt_;
  Matrix pi_;  // Π (empty: no θ prior)
};

}  // namespace ocp
