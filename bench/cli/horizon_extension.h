// Horizon continuation for tasks with a fixed step (TaskInfo::fixed_time_step): a solution over
// the first T_short stages seeds the problem over T_long > T_short stages. Its first T_short
// stages are the same stages, so the solution is kept as it is; the new stages get a stabilising
// tail: one LQ step of the tail, linearised at the short solution's last state x̄ and control ū
// (dynamics of stage T_short, the stage cost's gradient and Hessian there, the terminal cost's at
// x̄ as the final weight), whose time-varying affine feedback u_t = ū + k_t + K_t (x_t - x̄) is
// rolled out through the nonlinear dynamics (clamped to the control bounds). At an equilibrium
// (a swing-up's upright end) this holds it; elsewhere it is the LQ model's best continuation.
#pragma once

#include "ocp/problem.h"
#include "ocp/solve_report.h"

namespace ocp::bench {

// `longer` started from `shorter` (a report over longer's first stages: its controls, and its
// states if it has them, else their rollout): controls and states over all of longer's stages,
// θ carried within its bounds. Throws InvalidProblemError("horizon", ...) unless shorter covers
// between 1 and longer.horizon() - 1 stages.
Problem ExtendedStart(const Problem& longer, const SolveReport& shorter);

}  // namespace ocp::bench
