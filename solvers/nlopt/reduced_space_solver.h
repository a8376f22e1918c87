// Reduced-space NLP baselines on the ShootingForm with NLopt: variables (U, θ), objective
// J(U, θ) by a rollout, exact gradient by the adjoint recursion (ShootingForm::ReducedGradient),
// control and parameter bounds as NLopt box bounds. Algorithms:
//   slsqp — LD_SLSQP (Kraft 1988): a dense SQP with a BFGS Hessian; its QP is O(n³) in
//           n = T·nu + np, which is the point of including it (see the benchmark).
//   lbfgs — LD_LBFGS (NLopt's limited-memory BFGS, Lukšan's implementation, with its own bound
//           handling).
//   mma   — LD_MMA (Svanberg's method of moving asymptotes).
// NLopt has no iteration count: `iterations` and `function_evaluations` are objective-and-
// gradient evaluations. Converged only when the projected gradient ‖z − P(z − ∇J)‖∞ is at most
// gradient_tolerance · max(1, |J|) at the end, with a companion test against far iterates
// (GradientThreshold, nlopt_status.h), and NLopt did not
// fail (a round-off stop is no failure); otherwise
// MAXEVAL is max_iterations and a stop on ftol/xtol (or a throw of NLopt's) is a numerical
// failure with both reasons, unless the transcription's KKT error certifies the answer
// (kkt_certification_tolerance; not after a forced stop).
#pragma once

#include <string>

#include "ocp/problem.h"
#include "ocp/solve_report.h"

namespace ocp {

struct NloptReducedOptions {
  enum class Algorithm { kSlsqp, kLbfgs, kMma };
  Algorithm algorithm = Algorithm::kSlsqp;
  bool optimize_parameters = true;        // false: θ held at its initial value
  double gradient_tolerance = 1e-7;       // relative projected gradient at convergence (see above)
  double relative_cost_tolerance = 1e-15;  // NLopt ftol_rel (tiny: let the gradient test decide)
  double relative_step_tolerance = 0.0;   // NLopt xtol_rel (0: off)
  int max_evaluations = 20000;            // NLopt maxeval
  int lbfgs_memory = 10;                  // stored corrections for lbfgs
  // A numerical failure on ftol/xtol, round-off or NLopt's generic failure (not a forced stop)
  // is converged ("acceptable") if the transcription's KKT error at the answer (kkt_residual.h:
  // the check every solver's answer gets in the tables) is at most this; else it stays one and
  // reports that error. 0: no certification. Every solver family's option of the name.
  double kkt_certification_tolerance = 1e-6;
  bool verbose = false;                   // one line per 100 evaluations on stderr

  bool IsValid(std::string* why) const;
};

class NloptReducedSolver {
 public:
  explicit NloptReducedSolver(Problem problem, NloptReducedOptions options = {});
  SolveReport Solve();
  SolveReport Solve(const Matrix& initial_controls, const Vector& initial_theta);
  // "slsqp", "lbfgs" or "mma", with "-fixed-theta" when θ is not optimised.
  std::string name() const;

 private:
  SolveReport SolveUnchecked(const Matrix& initial_controls, const Vector& initial_theta);  // Solve() without ApplyStatusRule
  Problem problem_;
  NloptReducedOptions options_;
};

}  // namespace ocp
