// Checks a model's derivatives against central finite differences (as Ceres' GradientChecker
// does for cost functions). Used by the test suite over every registered task, and available
// to users who write their own models.
#pragma once

#include <string>

#include "ocp/constraint_model.h"
#include "ocp/cost_model.h"
#include "ocp/dynamics_model.h"
#include "ocp/finite_difference.h"

namespace ocp {

// Outcome of one check at one point. Errors are max_ij |A_ij - B_ij| / max(1, max_ij |B_ij|)
// with A the model's derivative and B the finite-difference one: relative to the size of the
// derivative, absolute where it is smaller than 1.
struct DerivativeCheckResult {
  double first_order_error = 0.0;   // Jacobian of F or c, or gradient of ℓ
  double second_order_error = 0.0;  // λ-weighted Hessian of F or c, or Hessian of ℓ
  // False for a dynamics model without second derivatives (HasSecondDerivatives() false): only
  // its Jacobian is compared, and the second-order matrices are empty.
  bool second_order_checked = true;
  Matrix model_first, reference_first;    // the two first-order derivatives compared
  Matrix model_second, reference_second;  // the two second-order derivatives compared
  // One line: both errors and the (row, column) of the worst entries.
  std::string Summary() const;
};

// Finite-difference options whose steps are relative to 1 for the first `n_state_control`
// components of z and to |θ_i| for the parameters (whose natural sizes vary widely; to 1 where
// θ_i = 0, which has no size: a step of 1e-12 · ε measured round-off only).
FiniteDifferenceOptions ParameterScaledSteps(int n_state_control, const ConstVectorRef& theta);

// Compares Jacobian and WeightedHessian(λ) of `model` at (x, u, p) with finite differences.
DerivativeCheckResult CheckDynamicsDerivatives(const DynamicsModel& model, const ConstVectorRef& x,
                                               const ConstVectorRef& u, const ConstVectorRef& p,
                                               const ConstVectorRef& lambda,
                                               const FiniteDifferenceOptions& options = {});
// Compares Jacobian and WeightedHessian(λ) of a path or terminal constraint (terminal: empty u).
DerivativeCheckResult CheckConstraintDerivatives(const ConstraintModel& constraint, const ConstVectorRef& x,
                                                 const ConstVectorRef& u, const ConstVectorRef& p,
                                                 const ConstVectorRef& lambda,
                                                 const FiniteDifferenceOptions& options = {});
// Compares Gradient with central differences of Evaluate, and the Hessian of GradientAndHessian
// with central differences of Gradient (second differences of values lose every digit where |ℓ|
// is large).
DerivativeCheckResult CheckCostDerivatives(const CostModel& cost, const ConstVectorRef& x, const ConstVectorRef& u,
                                           const ConstVectorRef& p, const FiniteDifferenceOptions& options = {});

}  // namespace ocp
