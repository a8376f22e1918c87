// Convergence studies of a discretisation: one task solved at several horizons over the same
// final time, the observed order of its cost's convergence and a Richardson extrapolation of the
// continuous optimum, for comparing a discretised optimum with a published continuous value.
//
// With horizons T_k = r^k T_0 (one constant factor r) and optimal costs J_k, if
// J_k ≈ J* + C h_k^p then successive differences d_k = J_k − J_{k−1} shrink by r^p:
//   observed order   p_k = log(|d_{k−1}| / |d_k|) / log r               (from three grids)
//   extrapolation    J*_k = J_k + d_k / (r^{p_k} − 1)                      (Richardson)
//   estimated error  |J*_k − J_k| = |d_k / (r^{p_k} − 1)|                   (of J_k, by the same law)
// The estimates are only meaningful in the asymptotic range: where two differences change sign
// or one vanishes, the row says so and leaves p and J* undefined (NaN).
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "ocp/solve_report.h"
#include "problems/registry.h"
#include "solver_registry.h"

namespace ocp::bench {

struct ConvergenceRow {
  int horizon = 0;
  SolveStatus status = SolveStatus::kNotRun;
  int iterations = 0;
  double cost = 0.0;            // J_k
  double difference = 0.0;      // d_k = J_k − J_{k−1} (NaN on the first grid)
  double observed_order = 0.0;  // p_k (NaN on the first two grids or outside the asymptotic range)
  double extrapolated = 0.0;    // J*_k (NaN where p_k is)
  double estimated_error = 0.0;  // |J*_k − J_k|, the discretisation error of J_k (NaN where p_k is)
  double reference_error = 0.0;  // J_k − the task's reference (NaN if none)
  std::string note;             // why p_k is undefined, or a solve that did not converge
};

// The order and extrapolation columns for costs at horizons that grow by one constant factor.
// Throws PlanError if the horizons are fewer than 2, not increasing, or not geometric.
std::vector<ConvergenceRow> ConvergenceColumns(const std::vector<int>& horizons, const std::vector<double>& costs,
                                               double reference = std::numeric_limits<double>::quiet_NaN());

struct ConvergenceStudy {
  std::string task, solver;
  Integrator integrator = Integrator::kRK4;
  tasks::TaskReference reference;  // the task's published continuous optimum, if any
  std::vector<ConvergenceRow> rows;

  std::string Text() const;  // aligned table, with the reference and its source
  std::string Csv() const;   // header + one line per horizon
};

// Solves `task` with `solver` at every horizon (each from the task's own guess) and fills the
// table; a solve that is not converged is kept, with its status in the row and its note. Throws
// PlanError for bad horizons (as ConvergenceColumns) or std::invalid_argument for an unknown task.
ConvergenceStudy StudyConvergence(const std::string& task, const std::string& solver, const std::vector<int>& horizons,
                                  const SolverSettings& settings, Integrator integrator);
// The same for a problem family of one's own: make(T) builds it on T stages over a fixed span.
ConvergenceStudy StudyConvergence(const std::function<Problem(int horizon)>& make, const tasks::TaskReference& reference,
                                  const std::string& solver, const std::vector<int>& horizons,
                                  const SolverSettings& settings);

}  // namespace ocp::bench
