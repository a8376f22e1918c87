// The augmented-Lagrangian inner problem of AugmentedLagrangianSolver: the original problem with
// its terminal equality constraint and state bounds moved into the costs (see
// augmented_lagrangian.h for the terms). Separate so that tests can check its derivatives.
#pragma once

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
  double rho = 1.0;
};

// The inner problem: same dynamics, control and parameter bounds; costs wrapped to read the
// shared multipliers (updated between solves, never during one); no terminal constraint and no
// state bounds. The wrapped terminal cost holds scratch space: one solver at a time.
Problem MakeAugmentedProblem(const Problem& problem, std::shared_ptr<const MultiplierState> multipliers);

}  // namespace ocp::al
