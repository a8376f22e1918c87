// Seeding one problem with another's solution: the two steps of horizon continuation
// (`--init continuation` in the CLI, bench/cli/initialization.h), usable on their own, e.g. to
// solve a long horizon from a short one in an outside project. Both return a copy of the target
// problem whose initial controls, initial states (ProblemDefinition::initial_states: multiple
// shooting and transcription take them as their iterate, single shooting tracks them) and θ come
// from the solution.
//
// ResampledStart — the same final time on a finer grid: controls piecewise constant in time (the
// coarse stage whose interval holds the fine stage's midpoint, clamped to the fine stage's
// bounds), states linear in time between the coarse nodes (if the report has them).
//
// ExtendedStart — the same step over more stages (a task whose horizon sets its final time): the
// solution is kept on its own stages; the new stages get a stabilising tail, one LQ step
// linearised at the solution's last state x̄ and control ū (dynamics of the first new stage with
// its offset, that stage cost's gradient and Hessian, the terminal cost's at x̄ as the final
// weight), whose affine feedback u_t = ū + k_t + K_t (x_t - x̄) is rolled out through the nonlinear
// dynamics and clamped to the control bounds. At an equilibrium (a swing-up's upright end) it
// holds it; elsewhere it is the LQ model's best continuation. A stage cost not convex in u there
// gets the first shift of Q_uu in a ×10 ladder that makes it positive definite; a tail whose
// rollout leaves the finite numbers holds (x̄, ū) from there on.
#pragma once

#include "ocp/problem.h"
#include "ocp/solve_report.h"

namespace ocp {

// `fine` started from `coarse` (a report over the same final time on fewer stages); θ carried
// within fine's bounds when the sizes agree.
Problem ResampledStart(const Problem& fine, const SolveReport& coarse);

// `longer` started from `shorter` (a report over longer's first stages: its controls, and its
// states if it has them, else their rollout); θ carried within longer's bounds. Throws
// InvalidProblemError("horizon", ...) unless shorter covers between 1 and longer.horizon() - 1
// stages with longer's nu controls.
Problem ExtendedStart(const Problem& longer, const SolveReport& shorter);

}  // namespace ocp
