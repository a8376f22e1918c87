// switched_lq_sto: the Xu–Antsaklis switched LQ problem (switched_lq.h, OCS2 EXP0) written as a
// multi-mode problem (ocp/switching_time.h): θ = (d1, d2), the two mode durations, with the total
// d1 + d2 = 2 as a terminal equality constraint; the optimal switch is t1 = d1.
//   mode 1: ẋ = A1 x + B1 u, mode 2: ẋ = A2 x + B2 u (A_i, B_i as in switched_lq.h);
//   running cost L = ½((x2 − 2)² + u²) in both modes; no end-of-mode cost for mode 1; mode 2's
//   end cost ½(x1 − 4)² + ½(x2 − 2)² is the terminal cost.
// RK4 with its own quadrature of L: at the same T this is the same discretisation as
// switched_lq (the same quadrature, running_cost.h), so both give the same optimum.
// T = 200 (100 stages per mode); initial guess d = (1, 1), u = 0. Published optimum t1 ≈ 0.18967,
// J ≈ 9.7665.
#pragma once

#include "ocp/switching_time.h"
#include "problems/task_options.h"

namespace ocp::tasks {

SwitchingTimeDefinition MakeSwitchedLqStoDefinition(const TaskOptions& options = {});
Problem MakeSwitchedLqSto(const TaskOptions& options = {});

// Splits T stages over M modes as evenly as possible (the last modes take the remainder);
// throws InvalidProblemError("horizon") if a mode would get none.
std::vector<int> SplitStages(int horizon, int modes);

}  // namespace ocp::tasks
