// The augmented-Lagrangian inner problem of AugmentedLagrangianSolver: the original problem with
// its terminal equality constraint, terminal inequalities, state bounds and path inequalities
// moved into the costs (see
// augmented_lagrangian.h for the terms), and the outer loop's measurements and updates.
// Separate so that tests can check its derivatives.
#pragma once

#include <algorithm>
#include <memory>

#include "ocp/problem.h"

namespace ocp::al {

// Multipliers and penalty, shared by the wrapped costs of the inner problem and updated by the
// outer loop between inner solves (never during one).
struct MultiplierState {
  // Zero multipliers and penalty rho for a problem of this size.
  static MultiplierState Zero(const Problem& problem, double rho);

  Vector lambda;              // terminal equalities, nc
  Matrix mu_lower, mu_upper;  // state bounds, nx × (T + 1), column t for x_t (column 0 unused)
  Vector mu_path;             // path inequalities of every stage in order, total_path_constraints()
  Vector mu_terminal;         // terminal inequalities h(x_T; θ) ≤ 0, num_terminal_inequalities()
  double rho = 1.0;
};

// Largest violations of the original problem's constraints along a trajectory.
struct Violations {
  double equality = 0.0;  // max |c_T|
  double bounds = 0.0;    // max violation of the state bounds on x_1..x_T
  double path = 0.0;      // max(0, max g_t) and max(0, max h)
  double Largest() const { return std::max({equality, bounds, path}); }
};
// c (size nc) receives c_T(x_T; θ).
Violations MeasureViolations(const Problem& problem, const Matrix& X, const Matrix& U, const ConstVectorRef& theta,
                             Vector& c);
// The first-order update λ ← λ + ρc, μ ← max(0, μ + ρg) at the inner solution (ρ unchanged);
// terminal_values = c_T(x_T; θ) as MeasureViolations returned it.
void UpdateMultipliers(const Problem& problem, const Matrix& X, const Matrix& U, const ConstVectorRef& theta,
                       const Vector& terminal_values, MultiplierState& state);

// The inner problem: same dynamics, control and parameter bounds; costs wrapped to read the
// shared multipliers (updated between solves, never during one); no terminal constraint, state
// bounds, path or terminal inequalities. The wrapped costs hold scratch space: one solver at a time.
Problem MakeAugmentedProblem(const Problem& problem, std::shared_ptr<const MultiplierState> multipliers);

}  // namespace ocp::al
