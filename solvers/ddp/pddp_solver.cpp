#include "pddp_solver.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "pddp_workspace.h"
#include "regularization_schedule.h"
#include "../filter_line_search.h"
#include "ocp/initial_guess.h"
#include "ocp/kkt_residual.h"
#include "ocp/shooting_form.h"
#include "ocp/timing.h"

namespace ocp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A number for a reason string (%g: keeps tiny values readable).
std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// PddpOptions::active_set_sweeps, with −1 resolved: sweeps where the step taken is the LQ step
// itself (multiple shooting's linear update), none where a rollout follows it.
int ActiveSetSweeps(const PddpOptions& o, bool multiple, bool linear_update) {
  constexpr int kAutomatic = 50;
  if (o.active_set_sweeps >= 0) return o.active_set_sweeps;
  return multiple && linear_update ? kAutomatic : 0;
}

}  // namespace

bool PddpOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (second_order != SecondOrder::kFull && second_order != SecondOrder::kGaussNewton)
    return fail("second_order: unknown value");
  if (max_iterations < 0) return fail("max_iterations = " + std::to_string(max_iterations) + ": must be >= 0");
  if (!(gradient_tolerance >= 0.0 && std::isfinite(gradient_tolerance))) return fail("gradient_tolerance must be finite and >= 0");
  if (!(cost_tolerance >= 0.0 && std::isfinite(cost_tolerance))) return fail("cost_tolerance must be finite and >= 0");
  if (!(decrement_tolerance >= 0.0 && std::isfinite(decrement_tolerance))) return fail("decrement_tolerance must be finite and >= 0");
  if (!(kkt_certification_tolerance >= 0.0 && std::isfinite(kkt_certification_tolerance)))
    return fail("kkt_certification_tolerance must be finite and >= 0");
  if (!(initial_regularization >= 0.0) || !std::isfinite(initial_regularization))
    return fail("initial_regularization must be finite and >= 0");
  if (!(min_regularization > 0.0 && std::isfinite(min_regularization))) return fail("min_regularization must be finite and > 0");
  if (!(max_regularization > min_regularization)) return fail("max_regularization must exceed min_regularization");
  if (!(regularization_factor > 1.0)) return fail("regularization_factor must be > 1");
  if (!(min_regularization_factor == 0.0 ||
        (min_regularization_factor > 1.0 && min_regularization_factor <= regularization_factor)))
    return fail("min_regularization_factor must be 0 (a fixed factor) or lie in (1, regularization_factor]");
  if (!(regularization_increase_step >= 0.0 && regularization_increase_step < regularization_decrease_step &&
        regularization_decrease_step <= 1.0))
    return fail("regularization steps must satisfy 0 <= regularization_increase_step < regularization_decrease_step <= 1");
  if (active_set_sweeps < -1) return fail("active_set_sweeps must be >= 0, or -1 (automatic)");
  if (!(gauss_newton_regularization >= 0.0)) return fail("gauss_newton_regularization must be >= 0");
  if (!(armijo > 0.0 && armijo < 1.0)) return fail("armijo must lie in (0, 1)");
  if (!(divergence_threshold > 0.0)) return fail("divergence_threshold must be > 0");
  if (max_line_search_steps < 1) return fail("max_line_search_steps must be >= 1");
  if (!(feasibility_tolerance > 0.0 && std::isfinite(feasibility_tolerance))) return fail("feasibility_tolerance must be finite and > 0");
  if (threads < 1 || threads > 256) return fail("threads = " + std::to_string(threads) + ": must be in [1, 256]");
  return true;
}

PddpSolver::PddpSolver(Problem problem, PddpOptions options)
    : problem_(std::move(problem)), options_(options) {}

std::string PddpSolver::name() const {
  const bool full = options_.second_order == PddpOptions::SecondOrder::kFull;
  const std::string shooting = options_.multiple_shooting ? "-ms" : "";
  if (options_.optimize_parameters && problem_.np() > 0) return (full ? "pddp" : "pddp-gn") + shooting;
  return (full ? "ddp" : "ilqr") + shooting;
}

SolveReport PddpSolver::Solve() {
  return Solve(problem_.initial_controls(), problem_.nominal_theta(), problem_.initial_states());
}

SolveReport PddpSolver::Solve(const Matrix& initial_controls, const Vector& initial_theta) {
  return Solve(initial_controls, initial_theta, Matrix());
}

namespace {
// max_t ‖F(x_t, u_t, θ) - x_{t+1}‖∞ (0 for a rollout).
double MaxGap(const Problem& p, const Matrix& X, const Matrix& U, const Vector& theta) {
  Vector next(p.nx());
  double gap = 0.0;
  for (int t = 0; t < p.horizon(); ++t) {
    p.dynamics(t).Evaluate(X.col(t), U.col(t), theta, next);
    gap = std::max(gap, (next - X.col(t + 1)).cwiseAbs().maxCoeff());
  }
  return gap;
}
}  // namespace

SolveReport PddpSolver::Solve(const Matrix& initial_controls, const Vector& initial_theta, const Matrix& initial_states) {
  SolveReport report = SolveUnchecked(initial_controls, initial_theta, initial_states);
  ApplyStatusRule(&report);  // solve_report.h: one rule for every solver's status
  return report;
}

SolveReport PddpSolver::SolveUnchecked(const Matrix& initial_controls, const Vector& initial_theta, const Matrix& initial_states) {
  const Clock::time_point start = Clock::now();
  SolveReport report;
  report.solver = name();
  report.derivative_source = DerivativeSourceName(problem_.dynamics(0).derivative_source());
  if (!ValidateSolveInputs(options_, problem_, initial_controls, initial_theta, report)) return report;
  const Problem& p = problem_;
  const bool multiple = options_.multiple_shooting;
  const bool state_guess = initial_states.size() > 0 && (multiple || options_.track_state_guess);
  if (state_guess &&
      (initial_states.rows() != p.nx() || initial_states.cols() != p.horizon() + 1 || !initial_states.allFinite())) {
    report.status = SolveStatus::kInvalidProblem;
    report.reason = "initial guess: X must be a finite nx x (T+1) = " + std::to_string(p.nx()) + " x " +
                    std::to_string(p.horizon() + 1) + " matrix, got " + std::to_string(initial_states.rows()) +
                    " x " + std::to_string(initial_states.cols());
    return report;
  }

  if (const std::string constraints = p.ConstraintsBeyondBoxes(); !constraints.empty()) {
    report.status = SolveStatus::kInvalidProblem;
    report.reason = constraints + " need the augmented-Lagrangian outer loop (AugmentedLagrangianSolver, solver " +
                    name() + "-al)";
    return report;
  }
  const bool full = options_.second_order == PddpOptions::SecondOrder::kFull;
  bool use_dynamics_hessian = full;  // black-box models without second derivatives fall back to Gauss-Newton
  for (int t = 0; t < p.horizon(); ++t) use_dynamics_hessian = use_dynamics_hessian && p.dynamics(t).HasSecondDerivatives();
  if (full && !use_dynamics_hessian) report.derivative_source += " (no second derivatives: ran Gauss-Newton)";
  const int npo = options_.optimize_parameters ? p.np() : 0;
  const int T = p.horizon();
  const ShootingForm shooting(p);
  pddp::Workspace w(p, npo, use_dynamics_hessian);
  w.theta_curvature = options_.theta_curvature && npo > 0;
  for (int t = 0; t < T && w.theta_curvature; ++t) w.theta_curvature = p.dynamics(t).HasSecondDerivatives();
  if (options_.theta_curvature && npo > 0 && !w.theta_curvature)
    report.derivative_source += " (no second derivatives: theta_curvature ignored)";
  w.store_q = ActiveSetSweeps(options_, multiple, options_.linear_update) > 0;
  int active_set_passes = 0;     // backward passes repeated under a corrected active set
  int active_set_single = 0;     // ... of which after a single pivot
  int active_set_unsettled = 0;  // iterations whose set did not settle: box DDP's step taken
  int active_set_indefinite = 0;  // ... of which because a pass failed under a corrected set
  // The bounded LQ step (active_set_sweeps): after a backward pass that passed at μ, test its
  // active set against the set's own step and change it, repeating the pass, until the set is
  // consistent with its step. Where it is not within the sweeps or a pass fails under a
  // corrected set (Q_uu + μI indefinite on the new free rows), the box QP's gains are restored:
  // the step is the exact bounded LQ step or box DDP's, never one of an arbitrary active set.
  // The set is changed by block principal pivoting: every infeasible row at once while their
  // count falls (and for kBlockTries passes after its fewest), then one row at a time, which
  // cannot cycle on a strictly convex QP. (Measured: the sets that did not settle before came
  // from testing a projected step instead of the set's own — 100 of 189 iterations unsettled,
  // cart-pole T = 80, ddp-ms; with the set's own step that is 4 of 55. Single pivots are taken
  // with the full second order, in iterations that then end unsettled either way, most with
  // Q_uu indefinite under a corrected set: no iterate of the default plan changed by them.)
  auto refine_bounded_step = [&](double mu_passed, int sweeps) {
    constexpr int kBlockTries = 3;
    bool settled = false, indefinite = false;
    int fewest = std::numeric_limits<int>::max(), block_tries = kBlockTries;
    for (int sweep = 0;; ++sweep) {
      const int infeasible = pddp::RefineActiveSet(p, mu_passed, sweep == 0, w);
      if (infeasible == 0) {
        settled = true;
        break;
      }
      if (sweep == sweeps) break;
      bool block = true;
      if (infeasible < fewest) {
        fewest = infeasible;
        block_tries = kBlockTries;
      } else {
        block = block_tries-- > 0;
      }
      pddp::ChangeActiveSet(block, w);
      active_set_single += !block;
      w.use_active_set = true;
      const bool passed = pddp::BackwardPass(p, mu_passed, w);
      w.use_active_set = false;
      ++active_set_passes;
      if (!passed) {
        indefinite = true;
        break;
      }
    }
    if (!settled) {  // box DDP's gains again: its pass repeated, its Hessians reused
      ++active_set_unsettled;
      active_set_indefinite += indefinite;
      w.reuse_dynamics_hessians = true;
      pddp::BackwardPass(p, mu_passed, w);
      w.reuse_dynamics_hessians = false;
    }
  };
  // The backward pass at μ or, where it fails, at the least μ of the ladder μ_1 = max(f μ,
  // min_regularization), μ_{k+1} = f μ_k (f = regularization_factor) up to max_regularization
  // at which it passes. Passing is monotone in μ in practice, so the rung is found by galloping
  // on k (1, 2, 4, ...) and bisection: the rung a one-by-one ramp finds, in O(log) passes
  // instead of one per rung. (Measured: on the θ-free cart-pole, pddp-ms, the full terms were
  // indefinite up to max_regularization in 130 of 195 iterations, 23 failed passes each before
  // the Gauss-Newton fallback, 96 % of the solve's time.) Where the same terms failed at every
  // rung in the last search, the top rung is tried first. False: even max_regularization's rung
  // fails (μ is then above it); w then holds a failed pass.
  bool failed_at_top_last[2] = {false, false};  // Gauss-Newton terms, full terms
  auto regularised_backward_pass = [&](double& mu_io) {
    bool& failed_at_top = failed_at_top_last[w.contract_dynamics_hessians ? 1 : 0];
    if (pddp::BackwardPass(p, mu_io, w)) {
      failed_at_top = false;
      return true;
    }
    const double f = options_.regularization_factor;
    const double first = std::max(mu_io * f, options_.min_regularization);
    auto rung = [&](long k) {  // μ_k by repeated multiplication, as the one-by-one ramp computes it
      double value = first;
      for (long i = 1; i < k; ++i) value *= f;
      return value;
    };
    long top = 1;  // the last rung ≤ max_regularization (0 if none)
    if (first > options_.max_regularization) {
      top = 0;
    } else {
      for (double value = first; value * f <= options_.max_regularization; value *= f) ++top;
    }
    auto passes_at = [&](long k) {
      for (int t = 0; t < T; ++t) w.k[t].setZero();
      return pddp::BackwardPass(p, rung(k), w);
    };
    long failed = 0, passed = -1, last = -1;  // rungs known to fail / to pass; the last one run
    if (failed_at_top && top > 0) {  // the same terms failed at every rung last time
      last = top;
      if (passes_at(top)) passed = top;
      else failed = top;
    }
    for (long k = 1; top > 0 && passed < 0 && failed < top; k = std::min(2 * k, top)) {
      last = k;
      if (passes_at(k)) {
        passed = k;
        break;
      }
      failed = k;  // the loop ends once the top rung has failed
    }
    failed_at_top = passed < 0;
    if (passed < 0) {
      mu_io = top > 0 ? rung(top) * f : first;
      return false;
    }
    while (passed - failed > 1) {
      const long mid = failed + (passed - failed) / 2;
      last = mid;
      if (passes_at(mid)) passed = mid;
      else failed = mid;
    }
    mu_io = rung(passed);
    return last == passed || passes_at(passed);  // w must hold the pass at the chosen μ
  };
  w.multiple_shooting = multiple;
  pddp::StagePool pool(options_.threads);
  report.history.reserve(options_.max_iterations + 2);

  // Start: project the guess on the bounds and roll it out.
  w.theta = initial_theta.cwiseMax(p.theta_bounds().lower).cwiseMin(p.theta_bounds().upper);
  for (int t = 0; t < T; ++t) {
    const Bounds& b = p.control_bounds(t);
    w.U.col(t) = initial_controls.col(t).cwiseMax(b.lower).cwiseMin(b.upper);
  }
  double cost = std::numeric_limits<double>::quiet_NaN();
  int gauss_newton_iterations = 0;  // full second order: iterations that fell back to Gauss-Newton
  // Multiple shooting's update; the linear one gives way to the feasibility-driven one where its
  // line search fails with gaps open (see the failure branch below), at the iteration recorded.
  bool linear_update = options_.linear_update;
  int switched_update_at = -1;
  std::string start_note;  // how a state guess was used in single shooting, for the reason
  auto finish = [&](SolveStatus status, const std::string& reason) {
    report.status = status;
    report.reason = reason + start_note;
    report.fallback_iterations = gauss_newton_iterations;
    if (gauss_newton_iterations > 0)
      report.reason += " (" + std::to_string(gauss_newton_iterations) +
                       " iterations took Gauss-Newton steps: full terms indefinite, or regularised beyond "
                       "gauss_newton_regularization and beaten)";
    if (active_set_passes > 0)
      report.reason += " (" + std::to_string(active_set_passes) + " backward passes repeated under a corrected active set, " +
                       std::to_string(active_set_single) + " after a single pivot; " +
                       std::to_string(active_set_unsettled) + " iterations took box DDP's step, the set unsettled, " +
                       std::to_string(active_set_indefinite) + " of them with Q_uu indefinite under a corrected set)";
    if (switched_update_at >= 0)
      report.reason += " (from iteration " + std::to_string(switched_update_at) +
                       " the feasibility-driven update: the linear update's line search had failed with gaps open)";
    report.cost = cost;
    report.theta = w.theta;
    report.states = w.X;
    report.controls = w.U;
    report.max_bound_violation = shooting.InequalityViolation(w.X, w.U, w.theta);
    if (multiple) report.max_defect = MaxGap(p, w.X, w.U, w.theta);
    report.timing.total_s = SecondsSince(start);
    return report;
  };
  if (multiple && state_guess) {
    w.X = initial_states;
    p.InitialState(w.theta, w.X.col(0));
    cost = shooting.Cost(w.X, w.U, w.theta);
  } else if (shooting.Rollout(w.U, w.theta, w.X)) {
    cost = shooting.Cost(w.X, w.U, w.theta);
  } else if (!state_guess) {
    return finish(SolveStatus::kDiverged, "initial rollout is not finite");
  }
  if (!multiple && state_guess) {
    // Track the guess: linearise about (X̄, Ū), one backward pass (μ raised until it passes),
    // and a rollout at ε = 0 with its gains.
    const Matrix rollout = w.X;
    w.X = initial_states;
    p.InitialState(w.theta, w.X.col(0));
    Clock::time_point phase = Clock::now();
    pddp::EvaluateDerivatives(p, w, &pool);
    report.timing.derivatives_s += SecondsSince(phase);
    phase = Clock::now();
    double mu_track = options_.initial_regularization;
    w.contract_dynamics_hessians = true;
    bool passed = false;
    while (!(passed = pddp::BackwardPass(p, mu_track, w)) && mu_track <= options_.max_regularization)
      mu_track = std::max(mu_track * options_.regularization_factor, options_.min_regularization);
    report.timing.backward_s += SecondsSince(phase);
    phase = Clock::now();
    const double tracked = passed ? pddp::ForwardPass(p, 0.0, w) : INFINITY;
    report.timing.forward_s += SecondsSince(phase);
    if (tracked < cost || (std::isfinite(tracked) && !std::isfinite(cost))) {
      w.U = w.U_trial;
      w.X = w.X_trial;
      cost = tracked;
      start_note = " (start: the state guess tracked with one backward pass's gains)";
    } else {
      w.X = rollout;
      start_note = " (start: the open-loop rollout, cheaper than tracking the state guess)";
    }
  }
  report.initial_cost = cost;
  if (!std::isfinite(cost)) return finish(SolveStatus::kDiverged, "initial cost is not finite");

  double mu = options_.initial_regularization;
  FilterLineSearch filter;  // multiple shooting's line search over (J, Σ‖d_t‖₁) while gaps are open
  if (multiple) filter.Reserve(static_cast<std::size_t>(options_.max_iterations) + 1);
  bool filter_started = false;
  int roundoff_steps = 0;  // consecutive full steps accepted at the round-off level
  // A round-off stop found with μ > 0 is re-examined once at μ = 0: if the exact (unregularised)
  // model then predicts no decrease either, J is optimal to its round-off. μ itself says nothing
  // there: it is what earlier failures left (1e-10 against Q_uu's scale of 1 is no damping).
  bool newton_confirmation_tried = false;
  // Full second order: where the full terms needed μ > gauss_newton_regularization, the
  // Gauss-Newton step (its own μ, mu_gauss_newton) is line-searched too and the lower J wins.
  const bool compare_gauss_newton = use_dynamics_hessian && options_.gauss_newton_fallback;
  double mu_gauss_newton = 0.0;
  auto make_schedule = [&] {
    const double least = options_.min_regularization_factor > 0.0 ? options_.min_regularization_factor
                                                                   : options_.regularization_factor;
    return pddp::RegularizationSchedule(options_.regularization_factor, least,
                                        options_.min_regularization, options_.max_regularization,
                                        options_.regularization_decrease_step, options_.regularization_increase_step);
  };
  pddp::RegularizationSchedule schedule = make_schedule(), schedule_gauss_newton = make_schedule();
  for (int iteration = 1;; ++iteration) {
    // Derivatives along the current trajectory and the reduced gradient: the stopping test.
    Clock::time_point phase = Clock::now();
    pddp::EvaluateDerivatives(p, w, &pool);
    pddp::ReducedGradient(p, w);
    report.timing.derivatives_s += SecondsSince(phase);
    // The smaller of the two projected gradients (pddp::ReducedGradient): each vanishes exactly at
    // a stationary point; the open-loop one is inflated where the rollout is unstable, the one in
    // the gains' coordinates where the last gains fit the point poorly. (Measured on the solver
    // sweep, against the open-loop gradient alone: 99 converged rows fewer iterations, 10 more,
    // all of them augmented-Lagrangian rows whose inner stops moved; with the gains' gradient
    // alone 20 more, switched_lq's PDDP-GN 137 → 275.)
    const double stationarity =
        std::min(shooting.ProjectedGradientNorm(w.U, w.theta, w.grad_U, w.grad_theta, npo > 0),
                 shooting.ProjectedGradientNorm(w.U, w.theta, w.policy_grad_U, w.policy_grad_theta, npo > 0));
    report.stationarity = stationarity;
    const double scale = std::max(1.0, std::abs(cost));
    const double infeasibility = multiple && T > 0 ? w.gaps.cwiseAbs().maxCoeff() : 0.0;
    const bool feasible =
        infeasibility <= options_.feasibility_tolerance * std::max(1.0, w.X.cwiseAbs().maxCoeff());
    if (report.history.empty()) {
      report.history.push_back({0, SecondsSince(start), cost, infeasibility, stationarity, 0.0, mu});
    } else {
      report.history.back().stationarity = stationarity;
      report.history.back().infeasibility = infeasibility;
    }
    // The gradient test is relative to |J|, so that scaling the cost does not change it; by
    // itself it is fooled by a scaled iterate (from U = 1e150, J = 1e301 and a gradient of 1e150
    // pass it). So it is confirmed by the Newton decrement of the backward pass below: where the
    // step would still remove more than √gradient_tolerance of J, the iteration goes on.
    const bool gradient_small = stationarity <= options_.gradient_tolerance * scale && feasible;
    auto gradient_reason = [&] {  // built only when returned (no allocation inside an iteration)
      return "projected gradient " + Num(stationarity) + " <= gradient_tolerance * max(1, |J|)";
    };
    if (!gradient_small) {
      if (iteration > options_.max_iterations) break;
      report.iterations = iteration;
    }

    // Backward pass, with μ raised until every Q_uu (and W_θθ) is positive definite; in full
    // second order, past max_regularization, once more from μ = 0 with Gauss-Newton terms.
    phase = Clock::now();
    w.contract_dynamics_hessians = true;
    while (!regularised_backward_pass(mu)) {
      if (use_dynamics_hessian && options_.gauss_newton_fallback && w.contract_dynamics_hessians) {
        w.contract_dynamics_hessians = false;
        mu = 0.0;
        ++gauss_newton_iterations;
        continue;
      }
      report.timing.backward_s += SecondsSince(phase);
      if (gradient_small) return finish(SolveStatus::kConverged, gradient_reason() + " (no decrement: Q_uu indefinite)");
      return finish(SolveStatus::kNumericalFailure,
                    "Q_uu or W_theta_theta not positive definite even with regularization " + Num(mu));
    }
    const int sweeps = ActiveSetSweeps(options_, multiple, linear_update);
    if (sweeps > 0) refine_bounded_step(mu, sweeps);
    report.timing.backward_s += SecondsSince(phase);

    // The Newton decrement: with μ = μ_θ = 0 the predicted decrease -ΔJ(1) = ½ Σ Q_uᵀQ_uu⁻¹Q_u
    // (+ the θ term, projected on the bounds) is what the exact Newton step would still remove
    // from J. It is affine invariant, so unlike the gradient it is not inflated by the scaling
    // that unstable or long rollouts give their optimum (gradients of 10 at J's round-off).
    const double decrement = -(w.expected_linear + w.expected_quadratic);
    // The model is the exact Newton one only with the dynamics' curvature in it (full second
    // order, not its Gauss-Newton fallback: a Gauss-Newton model's decrement at round-off says
    // nothing of the gradient) and no regularisation.
    const bool exact_newton = use_dynamics_hessian && w.contract_dynamics_hessians && mu == 0.0 &&
                              (npo == 0 || w.theta_regularization == 0.0);
    if (gradient_small) {
      if (!(decrement > std::sqrt(options_.gradient_tolerance) * scale)) return finish(SolveStatus::kConverged, gradient_reason());
      if (iteration > options_.max_iterations) break;
      report.iterations = iteration;
    }
    if (feasible && exact_newton && decrement >= 0.0 && decrement <= options_.decrement_tolerance * scale) {
      return finish(SolveStatus::kConverged, "Newton decrement " + Num(decrement) +
                                                 " <= decrement_tolerance * max(1, |J|) (projected gradient " +
                                                 Num(stationarity) + ")");
    }

    // Multiple shooting with gaps open: the filter decides, on J's slope along the step and the
    // gaps' ℓ1 norm h. Once the gaps are closed (to feasibility_tolerance) the iteration is
    // single shooting's, Armijo on the expected decrease (TrialPoint leaves no gap to close).
    const bool use_filter = multiple && (!feasible || linear_update);
    const double gap_l1 = use_filter ? w.gaps.lpNorm<1>() : 0.0;
    if (use_filter && !filter_started) filter.Reset(gap_l1);
    filter_started = filter_started || use_filter;

    // Near the optimum the predicted decrease can fall below the round-off of J while the
    // Newton step still reduces the gradient: such steps are taken if they do not raise J by
    // more than round-off, a few times in a row at most; the gradient test decides.
    const double roundoff = 100.0 * std::numeric_limits<double>::epsilon() * scale;

    // Line search with backtracking on ε, on the gains of the last backward pass: single
    // shooting accepts when J's actual decrease is at least armijo × the expected one; multiple
    // shooting asks the filter (filter_line_search.h). Writes the trial buffers.
    struct LineSearch {
      bool accepted = false, h_type = false, below_roundoff = false;
      double step = 1.0, new_cost = kInf, predicted = kInf;
    };
    auto admissible = [&] {
      return !options_.trial_admissible || options_.trial_admissible(w.X_trial, w.U_trial, w.theta_trial);
    };
    auto line_search = [&]() {
      LineSearch r;
      const double slope = use_filter ? pddp::LinearStep(p, w) : 0.0;
      r.predicted = use_filter ? kInf : -(w.expected_linear + w.expected_quadratic);
      r.below_roundoff = r.predicted <= roundoff;
      for (int trial = 0; trial < options_.max_line_search_steps && !r.accepted; ++trial) {
        if (trial > 0) r.step *= 0.5;
        double actual = 0.0, trial_gaps = kInf;
        if (use_filter) {
          r.new_cost = linear_update ? pddp::LinearTrialPoint(p, r.step, w, &trial_gaps)
                                              : pddp::TrialPoint(p, r.step, w, &trial_gaps);
          if (!admissible()) continue;
          actual = r.new_cost - cost;
          const FilterLineSearch::Verdict verdict = filter.Judge(cost, gap_l1, slope, r.step, r.new_cost, trial_gaps);
          r.accepted = verdict != FilterLineSearch::Verdict::kRejected;
          r.h_type = verdict == FilterLineSearch::Verdict::kHType;
        } else {
          r.new_cost = multiple ? pddp::TrialPoint(p, r.step, w, &trial_gaps) : pddp::ForwardPass(p, r.step, w);
          if (!std::isfinite(r.new_cost) || !admissible()) continue;
          actual = r.new_cost - cost;
          const double expected = r.step * w.expected_linear + r.step * r.step * w.expected_quadratic;
          r.accepted = expected < 0.0 ? actual <= options_.armijo * expected : actual < 0.0;
        }
        if (!r.accepted && r.below_roundoff && r.step == 1.0 && actual <= roundoff && roundoff_steps < 3) {
          r.accepted = true;  // a full step at the round-off level (see above)
        }
      }
      return r;
    };
    phase = Clock::now();
    LineSearch chosen = line_search();

    // Q_uu + μI with μ large against Q_uu is a damped gradient step; the Gauss-Newton Q_uu keeps
    // the cost's curvature but not the dynamics'. Which is the better model differs between
    // tasks and along one solve (measured: the cart-pole's swing-up gains from Gauss-Newton far
    // from the optimum, the brachistochrone loses), so both steps are tried and the lower J wins.
    bool won_comparison = false;
    double comparison_backward_s = 0.0;  // timed as backward, not as line search
    if (compare_gauss_newton && w.contract_dynamics_hessians && mu > options_.gauss_newton_regularization) {
      const Clock::time_point gn_phase = Clock::now();
      w.X_trial.swap(w.X_alternative);  // keep the full step's trial point
      w.U_trial.swap(w.U_alternative);
      w.theta_trial.swap(w.theta_alternative);
      w.contract_dynamics_hessians = false;
      double mu_gn = mu_gauss_newton;
      bool passed = false;
      while (!(passed = pddp::BackwardPass(p, mu_gn, w)) && mu_gn < mu) {
        for (int t = 0; t < T; ++t) w.k[t].setZero();
        mu_gn = std::max(mu_gn * options_.regularization_factor, options_.min_regularization);
      }
      if (passed && sweeps > 0) refine_bounded_step(mu_gn, sweeps);
      w.contract_dynamics_hessians = true;
      comparison_backward_s = SecondsSince(gn_phase);
      report.timing.backward_s += comparison_backward_s;
      const LineSearch gauss_newton = passed ? line_search() : LineSearch();
      if (gauss_newton.accepted && (!chosen.accepted || gauss_newton.new_cost < chosen.new_cost)) {
        chosen = gauss_newton;
        won_comparison = true;
        mu_gauss_newton = mu_gn;
        ++gauss_newton_iterations;
      } else {
        w.X_trial.swap(w.X_alternative);
        w.U_trial.swap(w.U_alternative);
        w.theta_trial.swap(w.theta_alternative);
      }
    }
    const bool accepted = chosen.accepted, h_type = chosen.h_type, below_roundoff = chosen.below_roundoff;
    const double step = chosen.step, new_cost = chosen.new_cost, predicted = chosen.predicted;
    roundoff_steps = below_roundoff && accepted ? roundoff_steps + 1 : 0;
    report.timing.forward_s += SecondsSince(phase) - comparison_backward_s;

    if (accepted) {
      const double largest_state = w.X_trial.cwiseAbs().maxCoeff();
      if (!(largest_state <= options_.divergence_threshold)) {  // the report keeps the current iterate
        return finish(SolveStatus::kDiverged, "iterates diverge: the accepted step (cost " + Num(new_cost) +
                                                  ") takes a state to " + Num(largest_state) +
                                                  " > divergence_threshold; the problem may be unbounded below");
      }
      if (h_type) filter.Add(cost, gap_l1);
      const double change = cost - new_cost;
      w.X.swap(w.X_trial);
      w.U.swap(w.U_trial);
      w.theta.swap(w.theta_trial);
      cost = new_cost;
      if (!below_roundoff) newton_confirmation_tried = false;
      // Crocoddyl's rule: a long step says the model is trusted (less μ), a very short one that
      // it is not (more μ: shorter, better-conditioned steps, e.g. where feedback would drive
      // many controls into their bounds). A Gauss-Newton step that won the comparison updates
      // its own μ, and a long one lets the full terms try less μ too.
      const double mu_used = won_comparison ? mu_gauss_newton : mu;  // the record's μ: the step's
      if (won_comparison) {
        schedule_gauss_newton.AfterAcceptedStep(step, mu_gauss_newton);
        if (step > options_.regularization_decrease_step) schedule.AfterAcceptedStep(step, mu);
      } else {
        schedule.AfterAcceptedStep(step, mu);
      }
      report.history.push_back({iteration, SecondsSince(start), cost, 0.0, 0.0, step, mu_used});
      if (options_.iteration_callback) options_.iteration_callback(iteration, cost, w.theta);
      if (options_.verbose) {
        std::fprintf(stderr, "%s it %4d cost %.10e gaps %.1e step %.3g reg %.1e\n", report.solver.c_str(), iteration,
                     cost, infeasibility, step, mu_used);
      }
      // (Round-off-level steps say nothing about convergence; the gradient test judges them.) |ΔJ|:
      // with gaps open the filter accepts steps that raise J while they close the gaps, and a
      // one-sided test took any such rise for convergence (the cart-pole at T = 50, linear update:
      // stopped with J up by 1.9e-9, projected gradient 6.1e-6, KKT error 1.0e-6).
      if (step == 1.0 && !below_roundoff && (!multiple || feasible) &&
          std::abs(change) < options_.cost_tolerance * std::max(1.0, std::abs(cost))) {
        return finish(SolveStatus::kConverged, "relative cost change below cost_tolerance after a full step");
      }
    } else {
      report.history.push_back({iteration, SecondsSince(start), cost, 0.0, 0.0, 0.0, mu});
      if (below_roundoff) {
        const std::string detail = "no decrease above round-off of J is possible (predicted " + Num(predicted) +
                                   "); projected gradient " + Num(stationarity);
        // Acceptable if the gradient is nearly small enough, or if the model was the exact Newton
        // one at a feasible point: then J is optimal to its round-off, whatever the gradient says.
        if (stationarity <= std::sqrt(options_.gradient_tolerance) * scale || (feasible && exact_newton)) {
          return finish(SolveStatus::kConverged, "acceptable: " + detail);
        }
        if (feasible && !exact_newton && use_dynamics_hessian && !newton_confirmation_tried) {
          newton_confirmation_tried = true;
          mu = 0.0;  // the next iteration, at the same point, asks the exact model
          continue;
        }
        // The model cannot judge the point (Gauss-Newton's, or μ_θ > 0): the independent check
        // can. Measured: brachistochrone at T = 80, PDDP-GN at Ipopt's J to 10 digits with a
        // projected gradient of 2.7e-4 (the penalty's w = 1e6 scales it), KKT error 5.6e-7.
        if (feasible && options_.kkt_certification_tolerance > 0.0) {
          const KktCertification kkt = CertifyByKktError(TranscriptionForm(p), w.X, w.U, w.theta, npo == 0,
                                                         options_.kkt_certification_tolerance);
          if (kkt.certified) return finish(SolveStatus::kConverged, "acceptable: " + detail + kkt.text);
          return finish(SolveStatus::kNumericalFailure, detail + kkt.text);
        }
        return finish(SolveStatus::kNumericalFailure, detail);
      }
      mu = std::max(mu * options_.regularization_factor, options_.min_regularization);
      schedule.NoteIncrease();
      if (mu > options_.max_regularization && multiple && linear_update && !feasible) {
        // The linear update keeps the gaps second order in the step, so an iterate far from
        // feasible can leave the filter nothing to accept (measured: the cart-pole at T = 80,
        // J rising under h-type steps until μ = 1e11). The feasibility-driven update's rollout
        // closes the gaps with the full step: it takes over, from μ = 0 and an empty filter.
        linear_update = false;
        switched_update_at = iteration;
        mu = options_.initial_regularization;
        schedule.Reset();
        filter_started = false;
        continue;
      }
      if (mu > options_.max_regularization) {
        return finish(SolveStatus::kNumericalFailure, "line search found no decrease even with regularization " + Num(mu));
      }
    }
  }
  return finish(SolveStatus::kMaxIterations, "reached max_iterations = " + std::to_string(options_.max_iterations));
}

}  // namespace ocp
