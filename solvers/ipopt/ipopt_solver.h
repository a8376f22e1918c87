// Ipopt (interior point, exact sparse Hessian) on the TranscriptionForm: the baseline a careful
// user would set up, with the same initial guess PDDP gets (a rollout of the initial controls).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "ocp/problem.h"
#include "ocp/solve_report.h"

namespace ocp {

struct IpoptOptions {
  double tolerance = 1e-8;              // Ipopt "tol": scaled NLP error at convergence
  // "acceptable_tol": reported as converged (acceptable) if stuck there — Ipopt's acceptable
  // level, and also a stop on a tiny search direction at a point this close (with the
  // constraints within constraint_tolerance), which Ipopt itself calls a failure.
  double acceptable_tolerance = 1e-6;
  double constraint_tolerance = 1e-8;   // "constr_viol_tol": absolute max defect at convergence
  // A stop on a tiny search direction beyond acceptable_tolerance by Ipopt's own measure is
  // converged ("acceptable") if the iterate's transcription KKT error (kkt_residual.h: the check
  // every answer gets in the tables, with multipliers of its own; it includes the defects) is at
  // most this; else a numerical failure reporting that error. 0: no certification. The DDP
  // family's, the SQP's and the NLopt baselines' option of the name.
  double kkt_certification_tolerance = 1e-6;
  int max_iterations = 3000;            // "max_iter"
  int print_level = 0;                  // "print_level": 0 silent ... 12 everything
  std::string mu_strategy = "adaptive"; // "mu_strategy": adaptive (robust) or monotone (Fiacco-McCormick)
  std::string linear_solver = "mumps";  // "linear_solver": Debian's Ipopt 3.11 ships MUMPS
  // true: θ is a decision variable; false: θ is held at its initial value (as DDP / iLQR do).
  bool optimize_parameters = true;
  // true: the exact Lagrangian Hessian; false: Ipopt's limited-memory quasi-Newton (for comparison runs).
  bool exact_hessian = true;
  // Any other Ipopt option, passed through as given (e.g. {"nlp_scaling_method", "none"}).
  std::vector<std::pair<std::string, std::string>> string_options;
  std::vector<std::pair<std::string, double>> numeric_options;
  std::vector<std::pair<std::string, int>> integer_options;

  // Names the first field that breaks a rule; true if none does.
  bool IsValid(std::string* why) const;
};

// How Ipopt registers its own option `name` (any option of Ipopt's documentation, e.g. mu_init,
// nlp_scaling_method, max_soc): a number, an integer, a string, or kUnknown if it has none of
// that name. Values of such options go into IpoptOptions' numeric_options, integer_options and
// string_options; Ipopt checks their range when the solve sets them (invalid_options, naming it).
enum class IpoptOptionKind { kNumber, kInteger, kString, kUnknown };
IpoptOptionKind IpoptOptionKindOf(const std::string& name);

class IpoptSolver {
 public:
  explicit IpoptSolver(Problem problem, IpoptOptions options = {});
  // From a rollout of the problem's initial controls with its nominal θ.
  SolveReport Solve();
  // From (U, θ) and a state guess X (empty: the rollout of U); Solve() passes the problem's
  // initial_states.
  SolveReport Solve(const Matrix& initial_controls, const Vector& initial_theta,
                    const Matrix& initial_states = Matrix());

  const Problem& problem() const { return problem_; }

 private:
  SolveReport SolveUnchecked(const Matrix& initial_controls, const Vector& initial_theta,
                             const Matrix& initial_states);  // Solve() without ApplyStatusRule
  Problem problem_;
  IpoptOptions options_;
};

}  // namespace ocp
