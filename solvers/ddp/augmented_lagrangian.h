// Augmented-Lagrangian PDDP / DDP / iLQR for problems with a terminal equality constraint
// c(x_T; θ) = 0, terminal inequalities h(x_T; θ) ≤ 0, state bounds x_lo ≤ x_t ≤ x_hi
// (t = 1..T) and path inequalities g_t(x_t, u_t; θ) ≤ 0, which the shooting solvers cannot take
// directly. Control and parameter
// bounds stay in the inner solver's box QPs.
//
// The inner problem adds to the cost, with multipliers λ (equalities), μ ≥ 0 (inequalities:
// the path g_t, the terminal h and the bounds x − x_hi ≤ 0, x_lo − x ≤ 0) and one penalty ρ,
//   λᵀc + ½ρ‖c‖²                                 on the terminal cost, and
//   Σ (1/2ρ)(max(0, μ + ρg)² − μ²)               on the stage (x_t, u_t) and terminal (x_T) costs
// (the Powell–Hestenes–Rockafellar form: C¹, piecewise C²), with exact second derivatives
// (ρ c_zᵀc_z + Σ(λ + ρc)_i ∇²c_i for the equalities, ρ g_zᵀg_z + Σ(μ + ρg)_i ∇²g_i over the
// active path rows). Outer loop, after each inner solve warm-
// started from the last (U, θ):
//   λ ← λ + ρ c,   μ ← max(0, μ + ρ g),   ρ ← factor · ρ if the violation exceeds the tolerance
//   and did not fall below ¼ of its previous value (numerical failure beyond max_penalty)
// (the first-order update of Bertsekas 1982 and ALTRO, Howell et al. 2019). Converged when the
// inner solve converged at the final inner tolerance and the largest violation ≤
// constraint_tolerance. Early inner solves are inexact (see initial_inner_tolerance).
// The first inner solve starts from the given state trajectory (the problem's initial_states,
// or Solve's): a multiple-shooting inner solver starts from it, single shooting tracks it (as
// PddpSolver does); each later multiple-shooting solve starts from the last one's states, gaps
// and all. A problem with no constraint beyond the boxes is the inner solver's alone: one inner
// solve at the final tolerance, the reason saying so.
#pragma once

#include <string>

#include "ddp/pddp_solver.h"
#include "ocp/problem.h"
#include "ocp/solve_report.h"

namespace ocp {

struct AugmentedLagrangianOptions {
  PddpOptions inner;                    // the inner solver (PDDP, PDDP-GN, DDP or iLQR) and its tolerances
  double constraint_tolerance = 1e-8;   // max |c|, max state-bound and max path violation at convergence
  // Gradient tolerance of the first inner solve (relative, as PddpOptions'); ×0.1 per outer
  // iteration down to inner.gradient_tolerance, which the last solve must meet.
  double initial_inner_tolerance = 1e-4;
  double initial_penalty = 10.0;        // ρ_0
  double penalty_factor = 10.0;         // ρ growth when the violation stalls (> 1)
  double max_penalty = 1e12;            // numerical failure beyond this
  int max_outer_iterations = 50;        // multiplier updates
  // A funnel on the state bounds (Gould & Toint's funnel, on the bounds only): an inner trial
  // whose largest state-bound violation, relative to max(1, |bound|), exceeds
  // max(state_bound_funnel, 10 × that of the inner solve's start) is rejected by the inner line
  // search. The penalty alone cannot bound a subproblem whose model is singular beyond a bound
  // (goddard_rocket: a rocket burnt past its empty mass has T/m → ∞ and an unbounded altitude);
  // inside the funnel its minimum is the penalised one. ∞: no funnel.
  double state_bound_funnel = 0.1;
  bool verbose = false;                 // one line per outer iteration on stderr

  bool IsValid(std::string* why) const;
};

class AugmentedLagrangianSolver {
 public:
  explicit AugmentedLagrangianSolver(Problem problem, AugmentedLagrangianOptions options = {});
  // From the problem's initial controls, nominal θ and state guess (initial_states).
  SolveReport Solve();
  SolveReport Solve(const Matrix& initial_controls, const Vector& initial_theta);
  // With a state trajectory guess (nx × (T+1); empty: the rollout of the controls).
  SolveReport Solve(const Matrix& initial_controls, const Vector& initial_theta, const Matrix& initial_states);
  // The inner solver's name with "-al": "pddp-al", "ddp-al", ...
  std::string name() const;

 private:
  SolveReport SolveUnchecked(const Matrix& initial_controls, const Vector& initial_theta,
                             const Matrix& initial_states);  // Solve() without ApplyStatusRule
  Problem problem_;
  AugmentedLagrangianOptions options_;
};

}  // namespace ocp
