// The bilevel approach to parameters: an outer NLopt loop over θ alone around an inner DDP that
// solves for U at each θ, warm-started from the previous inner solution:
//   min_θ J*(θ),   J*(θ) = min_U J(U, θ)  (DDP / iLQR with θ fixed).
// Outer gradient by the envelope theorem: at a converged inner solution U*(θ),
//   dJ*/dθ = ∂J/∂θ (U*, θ) = V_θ at t = 0 of a PDDP backward pass at (U*, θ), computed here by
//   the adjoint recursion (ShootingForm::ReducedGradient), which gives the same number without a
//   second-order sweep. (It holds with control bounds, whose feasible set does not depend on θ.)
// Outer algorithms: LD_LBFGS, LD_SLSQP (gradient-based), LN_BOBYQA (derivative-free).
// An inner solve that does not converge stops the outer loop (NLopt forced stop) with its reason:
// its J* and envelope gradient would be wrong. Converged when the outer projected gradient
// ‖θ − P(θ − dJ*/dθ)‖∞ ≤ gradient_tolerance · max(1, |J*|) and the companion test of GradientThreshold (nlopt_status.h).
#pragma once

#include <string>

#include "ddp/pddp_solver.h"
#include "ocp/problem.h"
#include "ocp/solve_report.h"

namespace ocp {

struct BilevelOptions {
  enum class Outer { kLbfgs, kSlsqp, kBobyqa };
  Outer outer = Outer::kLbfgs;
  PddpOptions inner;                       // DDP by default; optimize_parameters is forced off
  double gradient_tolerance = 1e-7;        // relative outer projected gradient at convergence
  double relative_cost_tolerance = 1e-15;  // NLopt ftol_rel on J*
  double relative_step_tolerance = 1e-12;  // NLopt xtol_rel on θ (BOBYQA stops on it)
  int max_outer_evaluations = 500;         // NLopt maxeval (each one an inner solve)
  bool verbose = false;                    // one line per outer evaluation on stderr

  bool IsValid(std::string* why) const;
};

class BilevelSolver {
 public:
  explicit BilevelSolver(Problem problem, BilevelOptions options = {});
  SolveReport Solve();
  SolveReport Solve(const Matrix& initial_controls, const Vector& initial_theta);
  // "bilevel-lbfgs", "bilevel-slsqp" or "bilevel-bobyqa" (+ "-ilqr" with a Gauss-Newton inner).
  std::string name() const;

  // J*(θ) and, if gradient is non-null, dJ*/dθ, by an inner solve from `controls` (updated to the
  // inner solution). Returns NaN with *reason set if the inner solve does not converge.
  double OptimalCost(const Vector& theta, Matrix& controls, Vector* gradient, std::string* reason,
                     int* inner_iterations = nullptr) const;

 private:
  SolveReport SolveUnchecked(const Matrix& initial_controls, const Vector& initial_theta);  // Solve() without ApplyStatusRule
  Problem problem_;
  BilevelOptions options_;
};

}  // namespace ocp
