// Parameterized DDP (PDDP; seed 000_8bf13df05901b5cf.txt, DESIGN.md §3): co-optimises the
// controls U and the static parameters θ in one second-order sweep. With θ held fixed (or
// np = 0) the same code is DDP (full second order) or iLQR (Gauss-Newton).
//
// Backward pass (primes: t+1), over z = (x, u, θ) and the next variables (x', θ) = (F, θ):
//   Q_z  = ℓ_z + F_zᵀ V'_x + [0; 0; V'_θ]
//   Q_zz = ℓ_zz + F_zᵀ V'_xx F_z + F_zᵀ V'_xθ E + Eᵀ V'_θx F_z + Eᵀ V'_θθ E + V'_x·F_zz
// (E selects θ; the last term only in full second order), which is, block by block, the
// Q_x, Q_u, Q_θ, Q_xx, Q_uu, Q_ux, Q_uθ, Q_xθ, Q_θθ of DESIGN.md §3. Gains from the box QP
//   min_δu ½ δuᵀ(Q_uu + μI)δu + Q_uᵀ δu  s.t. u_lo ≤ ū + δu ≤ u_hi  →  k;
//   K = -Q_uu,ff⁻¹ Q_ux,f,  M = -Q_uu,ff⁻¹ Q_uθ,f on the free set f (zero rows where clamped),
// and the value over y = (x, θ) with K_y = [K M]:
//   V_y = Q_y + K_yᵀ Q_uu k + K_yᵀ Q_u + Q_yu k,   V_yy = Q_yy + K_yᵀ Q_uu K_y + K_yᵀ Q_uy + Q_yu K_y.
// Parameter step at t = 0: m = argmin ½ δθᵀ(W_θθ + μ_θ I)δθ + W_θᵀ δθ within the θ bounds, with
// W = V_0 (x_0 fixed) or W(θ) = V_0(x_0(θ), θ) chained through ∂x_0/∂θ.
// Forward pass: θ⁺ = θ̄ + εm, u_t⁺ = clamp(ū_t + εk_t + K_t δx_t + M_t δθ), rolled out on the true
// dynamics; ε halves until the actual decrease is ≥ armijo × the expected one,
// ΔJ(ε) = ε(Σ kᵀQ_u + mᵀW_θ) + ½ε²(Σ kᵀQ_uu k + mᵀW_θθ m).
// Regularisation μ (Levenberg-Marquardt) on Q_uu: × factor after a failed factorisation
// (the backward pass restarts), a failed line search or an accepted step ε ≤ 0.01; ÷ factor
// after an accepted step ε > 0.5 (to 0 below min_regularization) — Crocoddyl's rule; numerical
// failure when a failure pushes it above max_regularization — except in full second order with
// gauss_newton_fallback, where that iteration's backward pass drops V'_x·F_zz instead (far from a
// solution, large V'_x times the dynamics' curvature can make Q_uu indefinite beyond any μ;
// the Gauss-Newton Q_uu is not) and the next iteration tries the full terms again. Also, an
// iteration whose full terms needed μ > gauss_newton_regularization line-searches the
// Gauss-Newton step as well and keeps the lower J. The reason counts Gauss-Newton iterations. W_θθ is regularised
// by its own μ_θ ≥ μ, raised ×10 (from 1e-8 of its largest entry) until the parameter QP is
// convex, without repeating the backward pass. Full second order evaluates V'_x·F_zz at each
// stage of the backward pass, once V'_x is known (one forward-over-reverse sweep per stage, no
// per-output Hessians stored); a retry with more regularisation evaluates it again, since V'_x
// changed. With θ held fixed (DDP, iLQR) no derivative is taken with respect to θ, and constant
// cost Hessians (CostModel::HasConstantHessian) are computed once per solve.
// Stopping: projected gradient (confirmed by a Newton decrement below √gradient_tolerance · |J|,
// so that a scaled iterate cannot pass it) — the smaller of the open-loop one and that of J in
// the coordinates u_t = v_t + K_t δx_t + M_t δθ of the last backward pass's gains, which is zero
// where the open-loop one is but not grown by an unstable rollout's round-off
// (pddp::ReducedGradient) — or the Newton decrement with μ = 0 (converged); predicted
// decrease below round-off of J with the line search failing (converged "acceptable" if the
// gradient is within √gradient_tolerance or the model was the exact Newton one — a stop found
// with μ > 0 is re-examined once at μ = 0, at the same point — else certified by the
// transcription's KKT error, kkt_certification_tolerance, or numerical failure); cost change below cost_tolerance after a full step; max_iterations. Multiple
// shooting also needs its gaps closed to feasibility_tolerance.
#pragma once

#include <functional>
#include <string>

#include "ocp/problem.h"
#include "ocp/solve_report.h"

namespace ocp {

struct PddpOptions {
  // Full second order keeps the dynamics-Hessian terms V'_x·F_zz (DDP/PDDP); Gauss-Newton drops
  // them (iLQR and PDDP-GN): cheaper iterations, slower final convergence.
  enum class SecondOrder { kFull, kGaussNewton };
  SecondOrder second_order = SecondOrder::kFull;
  // Gauss-Newton passes (PDDP-GN, and full second order's fallback) keep the θ columns and rows
  // of V'_x·F_zz, Σ_i V'_x,i ∂²F_i/∂z∂θ (and of x_0(θ)): Gauss-Newton in the states and
  // controls, exact in the parameters. Where θ scales time (F = x + θ f Δτ + ...: durations,
  // t_f) that term is first order in f, and without it the θ step is a damped gradient's
  // (README, Convergence). Costs np forward directions per stage (the whole contraction nz);
  // Q_uu keeps its Gauss-Newton form; W_θθ can become indefinite, and μ_θ then rises until
  // W_θθ + μ_θ I is positive definite on all of θ (pddp_workspace.cpp, ParameterStep). Ignored
  // with θ held fixed or without second derivatives (then said in derivative_source).
  bool theta_curvature = false;
  // Optimise θ with U (PDDP). False holds θ at its initial value: plain DDP / iLQR.
  bool optimize_parameters = true;
  // Multiple shooting (the -ms solvers): the states are variables of their own and the gaps
  // d_t = F(x_t, u_t, θ) - x_{t+1} close along the iterations. The backward pass expands V'
  // around F(x_t, u_t, θ); the step is propagated on the linearised dynamics (so with full steps
  // the linearised gaps close at once: the step of an SQP whose QP is solved by the Riccati
  // sweep); the line search is the SQP's filter over (J, Σ‖d_t‖₁) (filter_line_search.h), so
  // large infeasible steps are taken while they pay. False: single shooting (the rollout of U
  // is the state trajectory, no gaps).
  bool multiple_shooting = false;
  // Multiple shooting's update. False (default): the feasibility-driven rollout of Crocoddyl's
  // FDDP, x⁺_{t+1} = F(x⁺_t, u⁺_t, θ⁺) - (1 - ε) d_t: a full step closes every gap, and from
  // the rollout of U the iterates are single shooting's. True: the linear update of direct
  // multiple shooting, (X, U, θ) + ε δ with δ propagated on the linearised dynamics, which keeps
  // a state guess's shape (the rollout replaces it at the first full step); the filter then
  // decides every step (the gaps are second order in the step, not closed). Where its line
  // search fails with gaps open, the feasibility-driven update takes over (the reason says from
  // which iteration).
  bool linear_update = false;
  // Single shooting given a state guess X̄ (Solve with initial_states, e.g. a coarser grid's
  // solution): the first rollout follows it, u_t = ū_t + K_t (x_t − x̄_t), with the gains K of
  // one backward pass about (X̄, Ū) — on an unstable system the open-loop rollout of Ū leaves
  // X̄ (a swing-up falls back), the optimal feedback keeps to it. Kept only if its cost is
  // below the open-loop rollout's (the reason says which start was taken). False: the guess's
  // states are ignored, as before.
  bool track_state_guess = true;
  // Multiple shooting: converged also needs max_t ‖d_t‖∞ ≤ this · max(1, ‖X‖∞).
  double feasibility_tolerance = 1e-9;
  int max_iterations = 500;           // outer iterations (one backward + one forward pass each)
  // Converged when the projected reduced gradient ‖(U,θ) - P((U,θ) - ∇J)‖∞ ≤ this · max(1, |J|)
  // and the step's predicted decrease (the backward pass's) is ≤ √this · max(1, |J|).
  double gradient_tolerance = 1e-9;
  // Also converged when the Newton decrement (the decrease the exact, unregularised Newton step
  // predicts, ½ gᵀH⁻¹g on the free set) is ≤ this · max(1, |J|) at a feasible point: a test not
  // fooled by the scaling of unstable or long rollouts, whose gradient can stay at 10 while J
  // is optimal to its round-off.
  double decrement_tolerance = 1e-20;
  // A round-off stop (no decrease above round-off is possible, the line search fails) that the
  // gradient cannot judge — a Gauss-Newton model, or a gradient inflated by the rollout's
  // scaling — is converged ("acceptable") if the transcription's KKT error at the iterate
  // (kkt_residual.h: the check every solver's answer gets in the tables) is ≤ this; else it is
  // a numerical failure that reports that error. 0: no certification. Ipopt's acceptable_tol.
  double kkt_certification_tolerance = 1e-6;
  // Also converged when an accepted full iteration changes J by less than this · max(1, |J|).
  double cost_tolerance = 1e-15;
  double initial_regularization = 0.0;   // μ at the start (0: exact Newton steps until a failure asks for more)
  double min_regularization = 1e-12;     // μ below this becomes 0
  double max_regularization = 1e10;      // μ above this: numerical failure
  double regularization_factor = 10.0;   // LM multiplier (> 1)
  // After an accepted step ε: μ ÷ regularization_factor if ε > regularization_decrease_step,
  // μ × regularization_factor if ε ≤ regularization_increase_step, else unchanged (Crocoddyl's
  // th_stepdec and th_stepinc). 0 ≤ increase < decrease ≤ 1. (Measured on the Gauss-Newton AL
  // rows with t_f free, which crawl at ε = 1/64 and μ = 100: an increase step of 0.02–0.13 moved
  // their iterations erratically, 3311–15076 on the hang glider against 24925, 4999–23970 on the
  // Goddard rocket, the quadrotor_sto from 573 to 766–1467; the defaults stay. Two other
  // schedules, measured on the solver sweep, the main plan and the horizon sweep, iterations of
  // the DDP family's distinct converged rows: Ceres' Levenberg-Marquardt update after a full
  // step, μ × max(1/factor, 1 − (2ρ − 1)³) with ρ the actual over the predicted decrease,
  // geometric mean 0.96, 0.985 and 1.00× with two rows more converged, but the cart-pole's DDP at
  // T = 400 in the 14.59 minimum; Tassa's accelerating factor (1.6 and 3), 0.97–0.99× with
  // statuses won and lost. Where μ alternates between 100 (full steps, ρ = 1.02) and 10
  // (ε = 1/1024) on lift_cruise, the step at 10 crosses the angle-of-attack penalty's wall
  // (J + 1.5e4 at ε = 1), which no rule on ρ or ε sees coming.)
  double regularization_decrease_step = 0.5;
  double regularization_increase_step = 0.01;
  // > 0: where the rule reverses μ's direction (up right after down, or down right after up),
  // the move's factor is the square root of the last one's, down to this; two moves the same way
  // restore regularization_factor (regularization_schedule.h), so a two-cycle between two rungs
  // closes onto a μ between them. 0: a fixed factor (Crocoddyl's rule). Measured against 0 on
  // the solver sweep, the main plan and the horizon sweep (iterations of the rows that converged
  // both ways): at √10 geometric means 0.956, 0.980 and 0.949, no status or cost changed, but
  // per row erratic (switched_lq's PDDP-GN 137 → 269, the Goddard rocket's PDDP-AL at T = 400
  // 1016 → 467); at 1.5 0.766, 0.948 and 0.934, with two rows in worse local minima (the θ-free
  // quadrotor's PDDP, J + 1.1e-5 relative; the acrobot's iLQR-MS at T = 200, 18.55 → 45.09). On
  // lift_cruise's Gauss-Newton AL with theta_curvature it did not remove the slow phase: μ then
  // settles between rungs, and steps of 1/1024 and full steps still alternate there. So it is
  // not the default.
  double min_regularization_factor = 0.0;
  // Full second order: an iteration whose Q_uu stays indefinite up to max_regularization uses
  // Gauss-Newton terms instead of failing (see above); and where the full terms need μ above
  // gauss_newton_regularization, the Gauss-Newton step (with its own μ, at most the full one's)
  // is line-searched too and the lower J wins. False: neither (full terms only, or failure).
  bool gauss_newton_fallback = true;
  // Q_uu + μI with μ large against Q_uu is a damped gradient step, the Gauss-Newton Q_uu a model
  // without the dynamics' curvature; neither is better everywhere, so past this μ both are tried.
  // ∞: never compare (the full terms alone, regularised up to max_regularization).
  double gauss_newton_regularization = 1e-4;
  // Control bounds: the backward pass's box QP fixes each stage's active set at δx = 0 (box DDP).
  // With sweeps > 0 the set is then corrected against the step itself in up to this many more
  // backward passes (no new derivatives): the set's own step is simulated on the linearised
  // dynamics, a free control it drives past a bound is held there, a held one whose multiplier
  // points into the box is released — by block principal pivoting (all such rows at once while
  // their number falls, then one at a time). A set that settles gives the exact bounded LQ step
  // (an SQP's QP step); one that does not within the sweeps, or under which Q_uu + μI is
  // indefinite, gives box DDP's step back. −1 (default): 50 where the step taken is that LQ
  // step (multiple shooting with linear_update), 0 where a rollout follows it (single shooting,
  // the feasibility-driven update). Measured with the linear update: the cart-pole swing-up
  // from 204 to 54 iterations (ddp-ms, T = 100) and 48–52 at T = 200…800, the acrobot
  // converged (ddp-ms 106, ilqr-ms 292; box DDP's steps 159 and 299; with the set tested on the
  // projected step instead of its own, 500 iterations, unconverged), the cart-pole
  // with θ free converged (pddp-ms 195, pddp-gn-ms 154). In single shooting, where the
  // nonlinear rollout re-clamps the controls, 50 sweeps were mixed: fewer iterations on the
  // quadrotor and switching-time tasks (quadrotor pddp 144 → 46, cartpole_sto pddp-al
  // 381 → 166, lift_cruise pddp-al 241 → 100), more on others (pendulum pddp 33 → 46,
  // quadrotor_sto pddp-gn-al 573 → 2493), the cart-pole's DDP in another minimum (J = 14.73),
  // and the passes' time often more than the iterations saved.
  int active_set_sweeps = -1;
  double armijo = 1e-4;                  // accept ε if actual/expected decrease ≥ this (in (0, 1))
  // Diverged (the step not taken) when an accepted step would take a state beyond this in
  // magnitude — Ipopt's diverging_iterates_tol; e.g. an augmented-Lagrangian subproblem that is
  // unbounded below where a penalised state bound lets the dynamics become singular.
  double divergence_threshold = 1e20;
  int max_line_search_steps = 30;        // ε = 1, ½, ¼, ... at most this many trials
  // Threads, the calling one included, for the per-stage derivative evaluation (Jacobians and
  // cost derivatives; the backward pass, which is sequential, and rollouts stay on the caller).
  // 1: none started. The results do not depend on it; benchmarks quote 1 as the headline.
  // It pays most where a stage's derivatives are expensive (finite differences of a physics
  // engine: the MuJoCo ant's derivatives 1.4–2× faster on 2 threads). On autodiff models of a
  // few µs per stage the threads claim small chunks of stages (stage_pool.h), so a late worker
  // cannot delay the sweep; measured on this 2-core machine (5 runs, medians), the derivative
  // sweep on 2 threads took 0.67× (cart-pole DDP) to 0.55× (quadrotor iLQR) of one thread's time,
  // where the pool before, one fixed half per thread woken by a condition variable, took 1.42×
  // on the cart-pole's DDP (slower than one thread) and 0.67× on the quadrotor's iLQR.
  int threads = 1;
  bool verbose = false;                  // one line per iteration on stderr
  // A trial point of the line search that this returns false for is rejected like one whose
  // cost is not finite (ε halves): e.g. the augmented-Lagrangian loop's funnel on the state
  // bounds, which keeps the inner iterates out of regions where the model is singular. Called
  // with the trial's (X, U, θ); empty: every finite trial is admissible. It must not throw.
  std::function<bool(const Matrix& X, const Matrix& U, const Vector& theta)> trial_admissible;
  // Called after every accepted iteration with (iteration, cost, θ) — e.g. to record the mode
  // durations of a switching-time problem. Empty: not called. It must not throw.
  std::function<void(int iteration, double cost, const Vector& theta)> iteration_callback;

  // Names the first field that breaks a rule and the rule; true if none does.
  bool IsValid(std::string* why) const;
};

class PddpSolver {
 public:
  explicit PddpSolver(Problem problem, PddpOptions options = {});

  // Solves from the problem's initial controls and nominal θ.
  SolveReport Solve();
  // Solves from a given (U, θ) (warm start, e.g. the previous MPC solution shifted).
  SolveReport Solve(const Matrix& initial_controls, const Vector& initial_theta);
  // Multiple shooting may start from a state trajectory too (nx × (T+1); x_0 is replaced by
  // x_0(θ)); empty: the rollout of the controls. Single shooting ignores it.
  SolveReport Solve(const Matrix& initial_controls, const Vector& initial_theta, const Matrix& initial_states);

  // "pddp", "pddp-gn", "ddp" or "ilqr" from the options, with "-ms" for multiple shooting.
  std::string name() const;
  const Problem& problem() const { return problem_; }
  const PddpOptions& options() const { return options_; }

 private:
  SolveReport SolveUnchecked(const Matrix& initial_controls, const Vector& initial_theta, const Matrix& initial_states);  // Solve() without ApplyStatusRule
  Problem problem_;
  PddpOptions options_;
};

}  // namespace ocp
