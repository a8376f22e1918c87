// Adaptive MPC in closed loop (the PDDP talk's headline application, seed 000: "DDP planning on
// a model with incorrect parameters → failure; PDDP with adaptive control → success").
//
// A plant x_{k+1} = F(x_k, u_k; θ_true) + process noise is measured, y_k = x_k + noise (seeded),
// and driven by one of four controllers that re-plan at every step over N stages, apply the
// first control, shift and warm-start:
//   kFixedWrong  DDP-MPC on the controller's initial (wrong) θ, never updated;
//   kTwoStage    Ceres moving-horizon estimation of (θ, x) over the last H steps
//                (MovingHorizonEstimator: full-state least squares with process noise, warm-
//                started from the previous window, an arrival cost carrying θ's information from
//                the data that left the window), then DDP-MPC on the estimate from x̂_k;
//   kJoint       one PDDP problem per step: H estimation stages (past controls fixed by equal
//                bounds, measurement residuals ½‖W_y (y − x)‖² as their cost) followed by the N
//                planning stages, parameters θ' = (θ, x_{k−H}) — estimation and planning in one
//                second-order sweep — with the same arrival cost for θ; the plan starts at the
//                window's prediction of x_k or, with joint_plan_from_measurement, at y_k;
//   kOracle      DDP-MPC on θ_true.
// Until H steps of history exist, the window is what there is (at least min_window steps; before
// that the estimators keep the initial θ). An estimator whose solve fails keeps its last good
// estimate (the step is logged). A lost (non-finite) measurement is left out of the estimation
// windows, and the controller starts its plan from the model's prediction of that state.
// Success is the scenario's test on the executed trajectory.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ceres/ceres_estimator.h"
#include "ddp/pddp_solver.h"
#include "ocp/problem.h"

namespace ocp {

struct AdaptiveMpcScenario {
  std::string name;
  std::shared_ptr<const DynamicsModel> model;  // one control step, parameterized by θ
  std::shared_ptr<const CostModel> stage_cost, terminal_cost;  // planning costs (same θ layout)
  Bounds control_bounds;
  Vector initial_control;      // the first plan's guess at every stage (empty: zeros on the bounds);
                               // also the restart after a failed plan
  Bounds theta_bounds;
  Vector theta_true, theta_initial;  // the plant's; the controllers' belief at the start
  Vector x0;
  int steps = 100;             // closed-loop steps
  int plan_horizon = 40;       // N
  int estimation_window = 20;  // H
  int min_window = 5;          // estimate only from this many steps of history on
  double time_step = 0.05;     // seconds per step, for traces
  double measurement_noise = 0.0, process_noise = 0.0;  // standard deviations (per state)
  unsigned seed = 1;
  Vector measurement_weight;   // W_y for both estimators, size nx
  Vector process_weight;       // W_w of the two-stage MHE, size nx
  Vector theta_prior_weight;   // pull towards the previous estimate (both estimators), size np
  // Both estimators' arrival cost for θ: the information of the data that has left the window,
  // carried as the prior ½(θ − θ̂)ᵀΠ(θ − θ̂) beside theta_prior_weight (the joint PDDP's exact
  // model counted as a process weight 100× the measurements'). Each step the window's own
  // information (ThetaInformation, without priors) is split evenly over its H stages, and the
  // share of the stage that leaves is added: Π ← λ(Π + Π_window / H), λ =
  // theta_forgetting, so that a θ that changes (a payload drop) is followed within ~1/(1 − λ)
  // steps. Without it, a window that carries no excitation (a balanced pole) fits the noise.
  // A change is detected when a window's data cost (priors left out) exceeds
  // change_detection_ratio × the running mean of the earlier ones (+1e-9): Π is dropped then.
  bool carry_theta_information = true;
  double theta_forgetting = 0.98;
  double change_detection_ratio = 4.0;
  std::vector<int> measurement_dropouts;  // steps whose measurement is lost (NaN): a sensor fault
  int change_step = -1;        // optional: θ_true becomes theta_after at this step (payload drop)
  Vector theta_after;
  // Where the joint PDDP's plan starts. false (the seed's J_combined): at the window's prediction
  // of the current state, the rollout from the estimated x_{k−H}. true: at the measurement y_k,
  // as the other controllers' plans do; a reset stage after the window (its measurement residual
  // on the prediction, then x⁺ = y_k) joins the two, so that estimation and planning share θ but
  // a window that cannot reproduce the measurements (a rollout through contacts that amplifies
  // x_{k−H}'s error) does not move the plan's start. The plan is then one stage later in the
  // joint problem, the same N stages long.
  bool joint_plan_from_measurement = false;
  PddpOptions planner;         // per-step DDP (θ fixed) and joint PDDP options (iteration budget)
  CeresEstimatorOptions estimator;  // the two-stage MHE's Ceres options (e.g. numeric-diff Jacobians)
  // The two-stage MHE (mpc/moving_horizon_estimator.h): W_0 of its arrival cost on the window's
  // first state (empty: none) and whether each window starts from the previous one's solution.
  Vector state_arrival_weight;
  bool warm_start_estimator = true;
  std::function<bool(const Matrix& states)> success;  // on the executed states x_0..x_steps
};

enum class AdaptiveController { kFixedWrong, kTwoStage, kJoint, kOracle };
std::string ControllerName(AdaptiveController controller);

struct ClosedLoopStep {
  int step;
  double time;
  Vector x, y, u, theta_estimate;
  double solve_ms;       // the whole step: estimation and planning
  double estimation_ms;  // its estimation part (MHE + arrival update; the joint PDDP: the arrival update)
  std::string status;  // the planner's (or estimator's, if it failed) status at this step
};

struct ClosedLoopResult {
  std::string scenario, controller;
  bool success = false;
  double cost = 0.0;            // Σ stage cost of the executed trajectory + terminal cost (θ_true)
  double final_theta_error = 0.0;  // ‖θ̂ − θ_true‖∞ / ‖θ_true‖∞ at the end
  // Max over the second half of the run of the largest relative error of θ̂'s components
  // (against the plant's θ at each step; after a change of θ, from the first step whose window
  // holds only data after it).
  double theta_error_second_half = 0.0;
  double solve_ms_median = 0.0, solve_ms_p95 = 0.0, solve_ms_max = 0.0;  // per step, nearest-rank quantiles
  double estimation_ms_median = 0.0, estimation_ms_p95 = 0.0;
  double planning_ms_median = 0.0;  // per step, the rest: planning (solve_ms − estimation_ms)
  double estimator_iterations_median = 0.0;  // Ceres iterations per MHE window (two-stage; else 0)
  int estimator_failures = 0;   // steps that kept the previous estimate
  std::vector<ClosedLoopStep> trace;
};

// Throws InvalidProblemError naming the field for an inconsistent scenario.
ClosedLoopResult RunClosedLoop(const AdaptiveMpcScenario& scenario, AdaptiveController controller);

// The seed's "executing plan on true model": kFixedWrong (θ_initial) or kOracle (θ_true) plans
// once, at the start, over the whole run (steps stages from x0, at most `iterations` DDP
// iterations from the scenario's control guess), and the plant runs that plan without feedback
// (with the scenario's process noise and θ change; measurements play no part). The report is
// RunClosedLoop's; its step times are the one plan's, and the first step's status is the plan's.
// A plan that ended in numerical_failure is its last accepted iterate and is run; only a
// non-finite one is replaced by the guess ("plan <status>; the guess"). Throws
// InvalidProblemError for an adaptive controller, iterations < 1 or an inconsistent scenario.
ClosedLoopResult RunOpenLoop(const AdaptiveMpcScenario& scenario, AdaptiveController controller, int iterations);

}  // namespace ocp
