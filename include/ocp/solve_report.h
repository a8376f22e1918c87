// SolveReport: what every solver returns, with the same fields (DESIGN.md §6).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "ocp/types.h"

namespace ocp {

// How a solve ended. The first two mean the returned solution is usable.
enum class SolveStatus {
  kConverged,         // stopping criteria met
  kMaxIterations,     // ran out of iterations; the last accepted iterate is returned
  kDiverged,          // iterates or rollouts became non-finite or unbounded
  kNumericalFailure,  // a factorisation or line search could not make progress
  kInvalidOptions,    // could not start: an option broke a rule (reason names it)
  kInvalidProblem,    // could not start: the problem does not suit this solver
  kNotRun,            // the report's initial state
};
std::string SolveStatusName(SolveStatus status);

// One row of the per-iteration log.
struct IterationRecord {
  int iteration = 0;
  double time_s = 0.0;          // wall time since the start of the solve
  double cost = 0.0;            // objective after the iteration
  double infeasibility = 0.0;   // max defect / constraint violation (0 for shooting)
  double stationarity = 0.0;    // projected reduced-gradient (or dual infeasibility) norm, ∞-norm
  double step = 0.0;            // accepted step length ε (0 if rejected)
  double regularization = 0.0;  // μ used in this iteration
};

// Wall-time split of a solve [s].
struct TimingBreakdown {
  double derivatives_s = 0.0;  // model derivatives (Jacobians, Hessians)
  double backward_s = 0.0;     // backward pass / KKT factorisation
  double forward_s = 0.0;      // forward pass / line search
  double total_s = 0.0;        // whole solve
};

struct SolveReport {
  std::string solver;                       // e.g. "pddp", "ilqr"
  SolveStatus status = SolveStatus::kNotRun;
  std::string reason;                       // why it ended, in words
  int iterations = 0;                      // the solver's iterations (nested solvers: inner iterations summed)
  int outer_iterations = 0;                // augmented-Lagrangian updates, bilevel outer evaluations; else 0
  int function_evaluations = 0;            // objective evaluations where the solver counts them; else 0
  int fallback_iterations = 0;             // iterations run with a weaker model than asked (full PDDP: Gauss-Newton terms)
  double cost = std::numeric_limits<double>::quiet_NaN();
  double initial_cost = std::numeric_limits<double>::quiet_NaN();
  double max_defect = 0.0;                  // max |x_{t+1} - F_t| (0 for single shooting: the rollout is exact)
  double max_bound_violation = 0.0;         // max violation of the inequalities: u, x, θ bounds and g_t ≤ 0
  double stationarity = std::numeric_limits<double>::quiet_NaN();  // final projected gradient ∞-norm
  std::string derivative_source;            // automatic / finite-difference / analytic
  Vector theta;                             // final parameters
  Matrix states;                            // nx × (T + 1)
  Matrix controls;                          // nu × T
  TimingBreakdown timing;
  std::vector<IterationRecord> history;

  // True for converged or max-iterations: the returned trajectory is a valid, finite iterate.
  bool usable() const { return status == SolveStatus::kConverged || status == SolveStatus::kMaxIterations; }
  // One line: solver, status, iterations, cost, stationarity, time.
  std::string BriefReport() const;
  // A table: the brief line, the reason, timings and the iteration log.
  std::string FullReport() const;
};

// The status rule, applied in one place by every solver to the report it returns, so that no
// solver can call a non-finite result a solution: a `converged` or `max_iterations` report needs
// a finite cost and a finite iterate (states, controls, θ), else it becomes `diverged`; a
// `converged` one also needs a finite stationarity, defect and bound violation, else it becomes
// `numerical_failure`. The reason names the rule that failed, then the solver's own words.
// (Whether the solver's convergence test itself is sound is each solver's job.) A report stopped
// by its iteration limit also gets IterationLimitProgress appended to its reason (once: a nested
// solver's report is not annotated twice), so that a crawl can be told from a stall.
void ApplyStatusRule(SolveReport* report);

// "; over its last N iterations the cost went A -> B (±r relative)": the cost's change over the
// last tenth of the recorded history (at least 5 iterations), relative to max(1, |A|); empty with
// fewer than two records or a non-finite cost.
std::string IterationLimitProgress(const SolveReport& report);
inline constexpr const char* kIterationLimitProgressMark = "iterations the cost went";

}  // namespace ocp
