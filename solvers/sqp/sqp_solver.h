// Sparse SQP on the TranscriptionForm: Newton-type SQP with the exact Lagrangian Hessian.
//
// Each iteration solves the QP  min ½ dᵀ(W + δI) d + ∇fᵀd  s.t.  J d + c = 0,  z_lo ≤ z + d ≤ z_hi
// by a primal-dual interior-point method (bounds by log barriers on the QP only; equalities in
// the KKT system), whose KKT systems
//     [ W + δI + Σ    Jᵀ  ] [Δd]
//     [ J            -εI  ] [Δy] = -r,      Σ = ζ_lo/s_lo + ζ_hi/s_hi,
// are factorised by SparseLdl (AMD + LDLᵀ, symbolic analysis once per solve). Inertia: the
// factorisation must show n positive and m negative pivots, else δ grows (×10 from 1e-8,
// Ipopt-style) and the QP restarts, so every QP is convex on the null space of J.
// Globalisation: the filter line search of Wächter & Biegler (2006) on (f, ‖c‖₁)
// (solvers/filter_line_search.h). A failed QP or line search at an infeasible iterate enters a
// feasibility restoration phase (least-distance Gauss-Newton steps toward c = 0, the linearised
// constraints as a quadratic penalty so that each QP is feasible, until the filter accepts the
// point; at most max_restorations); otherwise, or if that fails, the multipliers and the
// filter restart at the current iterate (at most max_restarts times); each is counted in the
// reason, and then the failure is reported as a numerical failure — unless the independent KKT
// check (kkt_residual.h) finds the iterate optimal to kkt_certification_tolerance.
// Stopping: Ipopt's KKT error with its scaling s_d (s_max = 100) on stationarity
// ∇f + Jᵀλ - ζ_lo + ζ_hi, primal infeasibility ‖c‖∞ and complementarity, below tolerance; or,
// as Ipopt's "solved to acceptable level", below acceptable_tolerance (with ‖c‖∞ below
// acceptable_constraint_tolerance) for acceptable_iterations consecutive iterations — where
// round-off puts a floor under the KKT error above tolerance (alpha_pinene: dual infeasibility
// 4.5e-8 from iteration 8 on, gradients of order 1e6), the reason saying so.
#pragma once

#include <string>

#include "ocp/problem.h"
#include "ocp/solve_report.h"

namespace ocp {

struct SqpOptions {
  double tolerance = 1e-8;          // KKT error at convergence (Ipopt's definition, see above)
  double constraint_tolerance = 1e-8;  // absolute max defect at convergence
  double acceptable_tolerance = 1e-6;  // Ipopt's acceptable_tol
  double acceptable_constraint_tolerance = 1e-6;  // max defect for an acceptable iterate
  int acceptable_iterations = 15;      // Ipopt's acceptable_iter; 0: no acceptable stop
  int max_iterations = 500;         // outer SQP iterations
  int max_qp_iterations = 200;      // interior-point iterations per QP
  double kkt_regularization = 1e-10;  // ε of the -εI block (keeps LDLᵀ quasi-definite)
  double bound_push = 1e-2;         // start strictly inside bounds by this (relative, as Ipopt's bound_push)
  bool optimize_parameters = true;  // false: θ held at its initial value
  // The start's multipliers: least squares on the stationarity condition (Ipopt's), kept if
  // ‖λ‖∞ is at most this (Ipopt's constr_mult_init_max); 0: λ = 0.
  double multiplier_init_max = 1000.0;
  // Restarts (multipliers and filter reset at the current iterate, see sqp_solver.cpp) before
  // a failed QP or line search is final.
  int max_restarts = 3;
  // Feasibility restorations (see sqp_solver.cpp: least-distance Newton steps onto c = 0 until
  // the filter accepts) where a QP or line search fails at an infeasible iterate, before a restart;
  // each takes at most max_restoration_iterations QPs.
  int max_restorations = 5;
  int max_restoration_iterations = 30;
  // ρ of the restoration QP's penalty (ρ/2)‖J d + c‖² on the linearised constraints.
  double restoration_penalty = 1e6;
  // A QP or line-search failure that no restoration or restart gets past is converged
  // ("acceptable") if the iterate's transcription KKT error (kkt_residual.h: the check every
  // solver's answer gets in the tables, with multipliers of its own) is at most this: the
  // SQP's multipliers, reset by the restarts, cannot judge the point then. Else a numerical
  // failure that reports that error. 0: no certification. The DDP family's option of the name.
  double kkt_certification_tolerance = 1e-6;
  bool verbose = false;             // one line per iteration on stderr

  bool IsValid(std::string* why) const;
};

class SqpSolver {
 public:
  explicit SqpSolver(Problem problem, SqpOptions options = {});
  SolveReport Solve();
  // From (U, θ) and a state guess X (empty: the rollout of U); Solve() passes the problem's
  // initial_states.
  SolveReport Solve(const Matrix& initial_controls, const Vector& initial_theta,
                    const Matrix& initial_states = Matrix());

 private:
  SolveReport SolveUnchecked(const Matrix& initial_controls, const Vector& initial_theta,
                             const Matrix& initial_states);  // Solve() without ApplyStatusRule
  Problem problem_;
  SqpOptions options_;
};

}  // namespace ocp
