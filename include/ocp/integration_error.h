// IntegrationError: how far a returned trajectory relies on the error of its discretisation.
//
// Every form optimises the discrete map x⁺ = F(x, u; θ) (integrator.h), so a trajectory can be an
// exact optimum of the discrete problem — KKT error 1e-10 (kkt_residual.h) — and still not be a
// solution of the continuous one: on a coarse grid an optimiser can find controls under which
// the integrator's error, not the physics, produces the objective (the hang glider with t_f held
// at T = 150: the SQP's "range" of 5396 m against the physical 1247 m). The KKT check cannot see
// that; this one can. At each stage it integrates the same continuous model from the returned
// x_t, with the returned u_t and θ held, in `refinement` times as many steps of the stage's own
// integrator (DynamicsModel::EvaluateRefined), and compares with the stage's map F(x_t, u_t; θ):
//
//   error = max_{t, i} |F_refined(x_t, u_t; θ)_i − F(x_t, u_t; θ)_i| / max(1, max_t |x_{t,i}|)
//
// — the local error of each step, estimated against a finer integration, per state relative to
// that state's range on the trajectory. It compares the map with itself at the returned points,
// so the trajectory's own gaps (a multiple-shooting iterate, an infeasible answer) do not enter,
// and an open-loop unstable system does not inflate it as a re-simulation from x_0 would. A
// well-resolved answer reads at the integrator's local error (the cart-pole's swing-up on 0.05 s
// RK4 steps: 4e-6; the coarsest grids of the benchmark up to 3e-2); one that lives on the
// integration error 0.2 and more (bench/cli/results_csv.h, kIntegrationErrorArtefact).
//
// Costs T refined evaluations of the dynamics (16 RK4 steps per stage by default): a check after
// a solve, like the KKT error. Not computed (reason says why) where a stage's model is not a
// discretised continuous one (a discrete map, a physics engine's step) or the trajectory's sizes
// do not match the problem.
#pragma once

#include <string>

#include "ocp/problem.h"

namespace ocp {

struct IntegrationError {
  bool computed = false;  // false: see reason; error is NaN
  std::string reason;
  double error = 0.0;     // the largest scaled difference (above)
  int stage = -1;         // where it is largest: stage t (the step from x_t) and state i
  int state = -1;
};

// The check above at (X, U, θ): X is nx × (T + 1), U nu × T. refinement ≥ 2.
IntegrationError ComputeIntegrationError(const Problem& problem, const Matrix& X, const Matrix& U,
                                         const ConstVectorRef& theta, int refinement = 16);

}  // namespace ocp
