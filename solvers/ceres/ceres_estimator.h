// Ceres on a LeastSquaresForm, in one of two formulations.
// Full state (default; moving-horizon estimation with process noise): parameter blocks x_0..x_H
// and θ; residual blocks
//   measurement  W_y (y_t − S x_t)            on x_t        (measured stages)
//   process      W_w (x_{t+1} − F_t(x_t, u_t; θ)) on x_t, x_{t+1}, θ   (= W_w w_t)
//   arrival      W_0 (x_0 − x̄_0)              on x_0        (if any weight > 0)
//   prior        W_θ (θ − θ̄)                  on θ          (if any weight > 0)
// Single shooting (the exact-model limit W_w → ∞: w ≡ 0): parameter blocks x_0 and θ, one residual
// block holding every measurement residual of the rollout from x_0, its Jacobian by forward
// sensitivities ∂x_t/∂(x_0, θ); arrival and prior as above. Use it for parameter estimation
// with a model taken as exact: the full-state form with a large W_w is badly conditioned for
// Levenberg–Marquardt's diagonal damping (measured on alpha_pinene: 200 iterations without
// converging at W_w = 1e4), while the single-shooting problem has np + nx unknowns.
// Both use the Jacobians of the window's dynamics models (their autodiff derivatives: the same
// templated model as every other form) — or, full state with jacobians = kNumericDiff, Ceres'
// own central differences of the process residuals (DynamicNumericDiffCostFunction), for models
// that only evaluate (the MuJoCo ant). θ bounds become Ceres parameter bounds. Levenberg–
// Marquardt (trust region) with SPARSE_NORMAL_CHOLESKY on SuiteSparse: the normal equations are
// block-banded in the states with a dense θ border, which a sparse Cholesky factorises with
// little fill (SPARSE_SCHUR, eliminating the states, is the other natural choice).
// The report's theta is θ' = (θ, x_0), as the shooting form of the same window uses; its
// controls are the process noise w_t; cost = ½ Σ r² (Ceres' own cost).
#pragma once

#include <string>

#include "ocp/least_squares_form.h"
#include "ocp/solve_report.h"

namespace ocp {

struct CeresEstimatorOptions {
  enum class Formulation { kFullState, kSingleShooting };
  Formulation formulation = Formulation::kFullState;
  // Process-residual Jacobians: the model's (kModel) or Ceres' numeric differentiation of the
  // model's values (kNumericDiff, central, Ceres' default relative step 1e-6; full state only).
  enum class Jacobians { kModel, kNumericDiff };
  Jacobians jacobians = Jacobians::kModel;
  int max_iterations = 500;  // the DDP family's and the SQP's budget
  double function_tolerance = 1e-15;   // Ceres: relative cost change
  double gradient_tolerance = 1e-14;   // Ceres: max-norm of the projected gradient, relative
  double parameter_tolerance = 1e-14;  // Ceres: relative step
  // Ceres calls a stop on function_tolerance or parameter_tolerance convergence; here it is
  // `converged` only if a scale-free first-order test also holds there: the Gauss-Newton step
  // on the free parameters would remove at most this share of the residual, ‖J_F δ‖ / ‖r‖ with
  // δ = argmin ‖J_F δ + r‖ (the square root of its predicted relative decrease), else a
  // numerical failure saying so (a stalled step is not a minimum) — unless the fit has a zero residual:
  // ‖r‖ ≤ zero_residual_tolerance · max(1, ‖r_0‖), where the residuals are round-off and their
  // cosine with J means nothing. A stop on gradient_tolerance is converged as Ceres says.
  double stationarity_tolerance = 1e-6;
  double zero_residual_tolerance = 1e-6;
  std::string linear_solver = "sparse_normal_cholesky";  // or "sparse_schur", "dense_qr"
  int threads = 1;
  bool verbose = false;                // Ceres' per-iteration log on stderr

  bool IsValid(std::string* why) const;
};

class CeresEstimator {
 public:
  explicit CeresEstimator(LeastSquaresForm form, CeresEstimatorOptions options = {});
  // From the window's start (LeastSquaresForm::StartStates: the rollout of the guesses, or
  // the measurements) and θ guess.
  SolveReport Solve() const;
  // From given states (nx × (H+1)) and θ: warm starts in moving-horizon estimation.
  SolveReport Solve(const Matrix& states, const Vector& theta) const;

 private:
  SolveReport SolveUnchecked(const Matrix& states, const Vector& theta_start) const;  // Solve() without ApplyStatusRule
  LeastSquaresForm form_;
  CeresEstimatorOptions options_;
};

}  // namespace ocp
