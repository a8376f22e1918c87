// The named steps of one PDDP iteration and the workspace they share (sized once per solve).
// PddpSolver drives them; they are public so that benchmarks and tests can time or check one
// step alone (e.g. a backward pass against a bare Riccati recursion).
#pragma once

#include <Eigen/Cholesky>

#include <limits>
#include <vector>

#include "box_qp.h"
#include "stage_pool.h"
#include "ocp/problem.h"

namespace ocp::pddp {

// Everything an iteration reads and writes. npo = the number of parameters optimised (np, or 0
// for DDP / iLQR); derivatives are taken over z = (x, u, θ) when θ is optimised and over (x, u)
// alone when it is held fixed (nd = nx + nu + npo directions: nothing differentiates θ needlessly).
struct Workspace {
  // second_order: full DDP/PDDP, which adds V'_x·F_zz, contracted stage by stage in the backward
  // pass (never stored as nx Hessians per stage).
  Workspace(const Problem& problem, int parameters_optimised, bool second_order);
  bool second_order;
  // With second_order: whether this backward pass adds V'_x·F_zz (false: a Gauss-Newton pass on
  // the stored first derivatives, see PddpOptions::gauss_newton_fallback).
  bool contract_dynamics_hessians = true;
  // A pass that does not contract V'_x·F_zz (Gauss-Newton) adds its θ columns and rows alone,
  // Σ_i V'_x,i ∂²F_i/∂z∂θ (PddpOptions::theta_curvature): the curvature that couples θ to the
  // states and controls, which is first order in f where θ scales time (F = x + θ f Δτ + ...).
  bool theta_curvature = false;
  // Run the backward pass on compile-time sizes where (nx, nu, npo) is one of the built-in
  // instantiations (backward_pass_fixed.h); false: always the dynamic-size steps (tests compare them).
  bool fixed_size_kernels = true;
  // Multiple shooting: X is a variable of its own, the gaps d_t = F(x_t, u_t, θ) - x_{t+1} may be
  // nonzero, and the backward pass expands V' around F(x_t, u_t, θ) instead of x_{t+1}
  // (V'_y ← V'_y + V'_yx d_t). Set before EvaluateDerivatives, which then fills gaps.
  bool multiple_shooting = false;

  int nx, nu, np, npo, nd, T;
  Matrix X, X_trial;          // states nx × (T+1): current and line-search trial
  Matrix U, U_trial;          // controls nu × T
  Vector theta, theta_trial;  // parameters np
  // Full second order: the full step's trial point while the Gauss-Newton step is tried too.
  Matrix X_alternative, U_alternative;
  Vector theta_alternative;
  std::vector<Matrix> jac;        // [F_x F_u (F_θ)] per stage, nx × nd
  Matrix gaps;                    // multiple shooting: d_t = F(x_t, u_t, θ) - x_{t+1}, nx × T
  Matrix dX, dU;                  // multiple shooting: the full linear step (δX, δU), nx × (T+1), nu × T
  std::vector<Vector> cost_grad;  // ∇ℓ_t over the nd directions
  std::vector<Matrix> cost_hess;  // ∇²ℓ_t, nd × nd
  std::vector<char> cost_hess_fixed;  // ∇²ℓ_t is constant (CostModel::HasConstantHessian) and already computed
  char terminal_hess_fixed = 0;       // the same for Φ
  Vector terminal_grad;           // ∇Φ over (x, θ optimised)
  Matrix terminal_hess;           // ∇²Φ, (nx + npo)²
  Matrix dyn_hess;                // V'_x·F_zz at the stage the backward pass is at, nd × nd
  Matrix dyn_theta_columns;       // its θ columns alone, nd × npo (theta_curvature)
  Eigen::LLT<Matrix> theta_llt;   // of W_θθ + μ_θ I: the parameter step's convexity test (theta_curvature)
  std::vector<Vector> k;          // feedforward gains, nu
  std::vector<Matrix> K, M;       // state (nu × nx) and parameter (nu × npo) feedback gains
  Vector m;                       // parameter step, npo
  // The stopping test's gradients (ReducedGradient): open loop, and in the coordinates
  // u_t = v_t + K_t δx_t + M_t δθ of the last gains (policy_...).
  Matrix grad_U, policy_grad_U;           // nu × T
  Vector grad_theta, policy_grad_theta;   // np
  Vector policy_costate;                  // nx: ReducedGradient's π_t
  Vector free_gradient;                   // nu: ReducedGradient's g_t without the controls at a bound
  double expected_linear = 0.0;     // ΔJ(ε) = ε · expected_linear + ε² · expected_quadratic
  double expected_quadratic = 0.0;
  double theta_regularization = 0.0;      // μ_θ used for the last parameter step

  // The bounded LQ step's control active set (PddpOptions::active_set_sweeps): per control and
  // stage −1 / +1 held at its lower / upper bound, 0 free. While use_active_set, the backward pass
  // holds exactly these rows (the free ones unbounded) instead of its box QP at δy = 0; with
  // store_q it keeps each stage's Q_u, Q_uu, Q_uy for the multipliers' test.
  bool store_q = false;
  bool use_active_set = false;
  Matrix active;                   // nu × T
  Matrix active_proposed;          // nu × T: RefineActiveSet's proposal
  std::vector<Vector> stage_Qu;    // nu
  std::vector<Matrix> stage_Quu;   // nu × nu (unregularised)
  std::vector<Matrix> stage_Quy;   // nu × (nx + npo)
  Vector control_multiplier;       // RefineActiveSet's scratch, nu
  // V'_x·F_zz of the box QP's pass (full second order, stored with store_q), reused while
  // reuse_dynamics_hessians: restoring box DDP's gains after an unsettled active set repeats
  // that pass exactly without its second-order work. (The corrected passes recompute it: their
  // V'_x, the multipliers of the corrected set, differ; measured, a Hessian frozen at the box
  // QP's multipliers left the cart-pole with θ free at max_iterations, J = 9.9.)
  bool reuse_dynamics_hessians = false;
  std::vector<Matrix> stage_dyn_hess;  // nd × nd

  // Scratch of the backward pass.
  Vector f, Vy, Qz, Qy, Quu_k, u_lower, u_upper, theta_lower, theta_upper, dx, dtheta, W_theta;
  Matrix Vyy, Vyy_sym, Qzz, P, Quu_reg, Qyy, Quy, Ky, QuuKy, W_thetatheta, theta_reg, x0_jac, x0_hess,
      rhs;
  BoxQp control_qp, theta_qp;
};

// One stage's box-QP bounds (lower, upper: the step's) under an active set: a held row's
// lower = upper = its bound, a free row unbounded.
template <class Active, class Vec>
void HoldActiveRows(const Active& active, Vec& lower, Vec& upper) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (active[i] < 0) {
      upper[i] = lower[i];
    } else if (active[i] > 0) {
      lower[i] = upper[i];
    } else {
      lower[i] = -kInf;
      upper[i] = kInf;
    }
  }
}

// Jacobians of F and gradients/Hessians of ℓ and Φ along (X, U, θ); constant cost Hessians
// only at the first call. With a pool, the stages are split across its threads.
void EvaluateDerivatives(const Problem& problem, Workspace& w, StagePool* pool = nullptr);
// ∇_U J, ∇_θ J (grad_U, grad_theta) and ∂J/∂v, ∂J/∂θ in the coordinates u_t = v_t + K_t δx_t +
// M_t δθ of the last backward pass's gains, without the rows of controls at a bound
// (policy_grad_U, policy_grad_theta; equal to the former before any pass, the gains being zero),
// by adjoint recursions on the stored derivatives. Both are zero exactly at a stationary point;
// the second is not grown by an unstable rollout's round-off (see the definition).
void ReducedGradient(const Problem& problem, Workspace& w);
// One backward pass with regularisation mu: gains k, K, M, the parameter step m and the
// expected-reduction terms. With w.second_order and w.contract_dynamics_hessians it adds
// V'_x·F_zz (full second order), evaluated at each stage once V'_x is known
// (DynamicsModel::WeightedHessian, forward-over-reverse for AutoDiff models).
// Returns false if some Q_uu + μI is not positive definite on its free set (W_θθ is
// regularised separately, see theta_regularization; false too if even that fails).
bool BackwardPass(const Problem& problem, double mu, Workspace& w);
// The backward pass's steps that the fixed-size kernel shares with the dynamic one:
// gains at stage t from w.Qz, w.Qzz, w.Quy (box QP on Q_uu + μI; K_y = [K M] = -Q_uu,ff⁻¹ Q_uy,f on the
// free set), adding to the expected-reduction terms; false if Q_uu + μI is not positive definite
// on its free set.
bool ComputeGains(const Problem& problem, int t, double mu, Workspace& w);
// m = argmin ½ δθᵀ(W_θθ + μ_θ I)δθ + W_θᵀ δθ within the θ bounds, W(θ) = V_0(x_0(θ), θ), from w.Vy, w.Vyy at t = 0.
bool ParameterStep(const Problem& problem, double mu, Workspace& w);
// The bounded LQ step's active-set test (needs w.store_q during the backward pass): simulates
// the set's own step δu_t = k_t + K_t δx_t + M_t δθ on the linearised dynamics (with the gaps in
// multiple shooting) and proposes, in w.active_proposed, each infeasible row's change: a free
// control beyond its bound is held there, a held one whose multiplier
// (Q_u + (Q_uu + μI) δu + Q_uy δy) has the wrong sign is released. from_gains: the active set is
// first read off the gains (the box QP's clamped rows). Returns the number of infeasible rows
// (0: the set is the bounded LQ step's); ChangeActiveSet applies the proposal and the caller
// repeats the backward pass with use_active_set.
int RefineActiveSet(const Problem& problem, double mu, bool from_gains, Workspace& w);
// Block principal pivoting (Júdice & Pires): block = every proposed change (the primal-dual
// active-set step), otherwise only the last infeasible row in stage-major order (Murty's single
// pivot, which cannot cycle on a strictly convex QP).
void ChangeActiveSet(bool block, Workspace& w);
// Rolls out θ⁺ = θ + εm, u⁺ = clamp(ū + εk + Kδx + Mδθ) into the trial buffers and returns the
// trial cost (+∞ if the rollout is not finite).
double ForwardPass(const Problem& problem, double step, Workspace& w);

// Multiple shooting. The full step of the last backward pass on the linearised dynamics:
// δθ = m (within the bounds), δx_0 = ∂x_0/∂θ δθ, δu_t = k_t + K_t δx_t + M_t δθ (within the
// control bounds), δx_{t+1} = F_z δz_t + d_t, into w.dX, w.dU, w.dtheta; returns the cost's
// directional derivative ∇J·δ, which is also the slope of TrialPoint's curve at ε = 0.
double LinearStep(const Problem& problem, Workspace& w);
// The feasibility-driven rollout (Crocoddyl's FDDP): θ⁺ = θ̄ + εm, u_t⁺ = clamp(ū_t + εk_t + K_t δx_t
// + M_t δθ), x_{t+1}⁺ = F(x_t⁺, u_t⁺, θ⁺) - (1 - ε) d_t, so a full step closes every gap and a
// partial one leaves (1 - ε) of each. Writes the trial buffers; returns the trial cost and sets
// *gap_l1 = (1 - ε) Σ_t ‖d_t‖₁ (+∞ for both if something is not finite).
double TrialPoint(const Problem& problem, double step, Workspace& w, double* gap_l1);
// The linear update instead (direct multiple shooting, the SQP's step): (X, U, θ) + ε(δX, δU, δθ)
// from LinearStep (controls and θ within their bounds, x_0 = x_0(θ)), which keeps a state guess's
// shape where the rollout above would replace it; *gap_l1 = Σ_t ‖F(x_t, u_t, θ) - x_{t+1}‖₁ there.
double LinearTrialPoint(const Problem& problem, double step, Workspace& w, double* gap_l1);

}  // namespace ocp::pddp
