// Integrated running costs of continuous-time tasks: the stage cost ∫ ℓ(x(s), u; θ) ds over one
// step, integrated along the dynamics by the same rule as the state (integrator.h,
// IntegrateRunningCost), with exact derivatives like every AutoDiff cost. A stage cost evaluated at
// (x_t, u_t) only (times Δt) is a rectangle rule: first order in Δt even with RK4 dynamics; this
// one is fourth order with RK4, without carrying the cost as an extra state (which also left iLQR
// with no curvature in u). Being a CostModel, it goes unchanged into every form that takes a
// Problem (shooting, transcription); estimation windows (least_squares_form.h) keep their
// point-wise residuals.
//
//   auto stage_cost = MakeIntegratedRunningCost(Car{}, Effort{}, Integrator::kRK4, dt);
//
// Dynamics is a continuous model ẋ = f(x, u; θ) and Running a stage cost ℓ(x, u; θ) per unit time
// (autodiff.h's conventions for both), with the same dimensions.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "ocp/autodiff.h"
#include "ocp/integrator.h"

namespace ocp {

template <class Dynamics, class Running>
struct IntegratedRunningCost {
  static_assert(Dynamics::kNx == Running::kNx && Dynamics::kNu == Running::kNu && Dynamics::kNp == Running::kNp,
                "the running cost and the dynamics it is integrated along take the same x, u and θ");
  static constexpr int kNx = Dynamics::kNx, kNu = Dynamics::kNu, kNp = Dynamics::kNp;

  // Throws InvalidProblemError for an unknown integrator, a stage length that is not finite and
  // > 0, or steps < 1.
  IntegratedRunningCost(Dynamics f_in, Running running_in, Integrator integrator_in, double dt_in, int steps_in = 1)
      : f(std::move(f_in)), running(std::move(running_in)), integrator(integrator_in), dt(dt_in), steps(steps_in) {
    ValidateIntegrator(integrator);
    ValidateIntegratorSteps(steps);
    if (!(std::isfinite(dt) && dt > 0.0)) {
      throw InvalidProblemError("time_step", "must be finite and > 0, got " + std::to_string(dt));
    }
  }

  template <class T>
  T operator()(const T* x, const T* u, const T* p) const {
    return IntegrateRunningCostSteps(f, running, integrator, dt, steps, x, u, p);
  }

  Dynamics f;             // ẋ = f(x, u; θ), the model the state is integrated with
  Running running;        // ℓ(x, u; θ) per unit time
  Integrator integrator;  // the same rule as the dynamics'
  double dt;              // the stage's length [s]
  int steps = 1;          // the same steps per stage as the dynamics'
};

// The stage cost ∫_t^{t+dt} ℓ ds for a stage of dynamics MakeDiscretizedDynamics(f, integrator,
// dt, steps).
template <class Dynamics, class Running>
std::shared_ptr<const CostModel> MakeIntegratedRunningCost(Dynamics f, Running running, Integrator integrator,
                                                           double dt, int steps = 1) {
  return MakeAutoDiffStageCost(
      IntegratedRunningCost<Dynamics, Running>(std::move(f), std::move(running), integrator, dt, steps));
}

}  // namespace ocp
