// The solver-independent KKT check (ocp/kkt_residual.h): small at answers that independent
// solvers agree on, whatever their own stationarity says; large where a point is not optimal,
// including a variable held at a bound the gradient pulls it off; bad input named.
#include "ocp/kkt_residual.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ddp/augmented_lagrangian.h"
#include "ddp/pddp_solver.h"
#include "ipopt/ipopt_solver.h"
#include "ocp/shooting_form.h"
#include "problems/lqr.h"
#include "problems/registry.h"
#include "sqp/sqp_solver.h"

namespace ocp {
namespace {

PddpOptions Ddp() {
  PddpOptions o;
  o.optimize_parameters = false;
  return o;
}

KktResidual Check(const Problem& p, const SolveReport& r, bool theta_fixed) {
  KktResidualOptions o;
  o.theta_fixed = theta_fixed;
  return ComputeKktResidual(TranscriptionForm(p), r.states, r.controls, r.theta, o);
}

TEST(KktResidual, LqrOptimumIsStationaryAndItsGuessIsNot) {
  const Problem p = tasks::MakeLqr();
  const SolveReport ddp = PddpSolver(p, Ddp()).Solve();
  ASSERT_EQ(ddp.status, SolveStatus::kConverged);
  const KktResidual at_optimum = Check(p, ddp, true);
  ASSERT_TRUE(at_optimum.computed) << at_optimum.reason;
  EXPECT_LT(at_optimum.error, 1e-10);
  EXPECT_LT(at_optimum.primal, 1e-12);  // a rollout has no defect
  // x_T's row: ∇Φ(x_T) + λ_T = 0, so λ_T is the negated terminal gradient (the costate).
  TranscriptionForm form(p);
  Vector grad(form.num_variables());
  const Vector z = form.Pack(ddp.states, ddp.controls, ddp.theta);
  form.ObjectiveGradient(z.data(), grad.data());
  const int nx = p.nx(), T = p.horizon();
  EXPECT_LT((at_optimum.multipliers.segment(T * nx, nx) + grad.segment(form.state_offset(T), nx)).norm(),
            1e-10 * (1.0 + grad.segment(form.state_offset(T), nx).norm()));

  SolveReport guess = ddp;
  guess.controls.setZero();
  ASSERT_TRUE(ShootingForm(p).Rollout(guess.controls, guess.theta, guess.states));
  const KktResidual at_guess = Check(p, guess, true);
  EXPECT_GT(at_guess.error, 1e-3);
  EXPECT_LT(at_guess.primal, 1e-12);
}

TEST(KktResidual, ShootingOptimumOfAnUnstableRolloutPassesWhereItsGradientDoesNot) {
  // The cart-pole with θ free ends with θ at its lower bounds (a light, short pole: an unstable
  // rollout over 4 s). At PDDP's answer the open-loop projected shooting gradient (the NLopt
  // baselines' measure; PDDP's own is taken in the coordinates of its gains) stays above 1; on
  // the transcription both its answer and Ipopt's are KKT points.
  const Problem p = tasks::FindTask("cartpole").make({100});
  PddpOptions o;
  o.max_iterations = 3000;
  const SolveReport pddp = PddpSolver(p, o).Solve();
  ASSERT_EQ(pddp.status, SolveStatus::kConverged) << pddp.reason;
  const ShootingForm shooting(p);
  Matrix gU;
  Vector gtheta;
  shooting.ReducedGradient(pddp.controls, pddp.theta, gU, gtheta);
  // What the check is for: the shooting gradient misleads.
  EXPECT_GT(shooting.ProjectedGradientNorm(pddp.controls, pddp.theta, gU, gtheta, true), 1.0);
  IpoptOptions io;
  io.tolerance = 1e-10;
  const SolveReport ipopt = IpoptSolver(p, io).Solve();
  ASSERT_EQ(ipopt.status, SolveStatus::kConverged) << ipopt.reason;
  EXPECT_NEAR(pddp.cost, ipopt.cost, 1e-6 * ipopt.cost);
  for (const SolveReport* r : {&pddp, &ipopt}) {
    const KktResidual k = Check(p, *r, false);
    ASSERT_TRUE(k.computed) << k.reason;
    EXPECT_LT(k.error, 1e-6) << r->solver << ": dual " << k.dual << ", primal " << k.primal;
    EXPECT_GE(k.active_bounds, p.np()) << r->solver;  // θ at its lower bounds
  }

  // θ freed at a point optimal only for fixed θ: ∂J/∂θ is not zero there.
  const SolveReport ddp = PddpSolver(p, Ddp()).Solve();
  ASSERT_EQ(ddp.status, SolveStatus::kConverged);
  EXPECT_LT(Check(p, ddp, true).error, 1e-6);
  EXPECT_GT(Check(p, ddp, false).error, 1e-3);
}

TEST(KktResidual, AVariableHeldAtTheWrongBoundIsNotStationary) {
  // The cart-pole's θ optimum is at the lower bounds; DDP's optimum with θ held at the upper
  // bounds is stationary for fixed θ, but as a point of the θ-free problem the gradient pulls θ
  // off those bounds (lighter is cheaper): the multipliers would have the wrong sign.
  ProblemDefinition def = tasks::FindTask("cartpole").make({100}).definition();
  const Vector upper = def.theta_bounds.upper;
  def.theta = upper;
  const Problem p(def);
  const SolveReport ddp = PddpSolver(p, Ddp()).Solve();
  ASSERT_EQ(ddp.status, SolveStatus::kConverged) << ddp.reason;
  ASSERT_EQ(ddp.theta, upper);
  EXPECT_LT(Check(p, ddp, true).error, 1e-6);
  const KktResidual free_theta = Check(p, ddp, false);
  ASSERT_TRUE(free_theta.computed);
  EXPECT_GT(free_theta.dual, 1e-3);
}

TEST(KktResidual, StateBoundActiveOverAnArc) {
  // Bryson–Denham: x ≤ 1/9 is active over an arc, with terminal equality constraints.
  const Problem p = tasks::FindTask("bryson_denham").make({});
  IpoptOptions io;
  io.tolerance = 1e-10;
  const SolveReport ipopt = IpoptSolver(p, io).Solve();
  ASSERT_EQ(ipopt.status, SolveStatus::kConverged) << ipopt.reason;
  const KktResidual k = Check(p, ipopt, false);
  ASSERT_TRUE(k.computed) << k.reason;
  EXPECT_LT(k.error, 1e-6) << "dual " << k.dual << ", primal " << k.primal << ", compl " << k.complementarity;
  EXPECT_GT(k.active_bounds, 0);
  // Pushed into the bound's infeasible side the point is no longer primal feasible.
  SolveReport shifted = ipopt;
  shifted.states.row(0).array() += 0.01;
  EXPECT_GT(Check(p, shifted, false).primal, 1e-3);
}

TEST(KktResidual, WeaklyActiveBoundsAtTheRobotArmOptimumAreVerified) {
  // At the arm's minimum-time optimum two of the controls sit on a bound with a zero multiplier:
  // the fit that first takes every near-bound variable out of the least squares meets a
  // wrong-sign residual there, and one that alternates their roles stopped at 4e-4 (the four
  // solvers that agree on t_f all read "not verified"). The line-searched fit verifies it.
  const Problem p = tasks::FindTask("robot_arm").make({});
  const SolveReport ipopt = IpoptSolver(p).Solve();
  ASSERT_EQ(ipopt.status, SolveStatus::kConverged) << ipopt.reason;
  const KktResidual k = Check(p, ipopt, false);
  ASSERT_TRUE(k.computed) << k.reason;
  EXPECT_LT(k.error, 1e-6) << "dual " << k.dual << ", primal " << k.primal << ", compl " << k.complementarity;
  EXPECT_GT(k.active_bounds, 100);
  // The same point with t_f 1 % shorter is infeasible (the final pose is missed), and the check says so.
  SolveReport shorter = ipopt;
  shorter.theta *= 0.99;
  EXPECT_GT(Check(p, shorter, false).error, 1e-4);
}

TEST(KktResidual, AWeaklyActiveBoundJustBeyondTheToleranceMayCarryASmallMultiplier) {
  // The Goddard rocket's thrust switches off after its singular arc. In the SQP's and PDDP-AL's
  // answers (the same optimum as Ipopt's to 2e-9 in J) a bound a little farther than
  // active_tolerance from the iterate carries a small multiplier, which Ipopt's error prices as
  // ν · distance. A fit that lets only near variables be active read 3.3e-6 and 1.3e-5 ("not
  // verified"), against the SQP's own 2.1e-9; the second fit, pricing such a ν by its
  // complementarity, reads 2.6e-8 and 7e-13.
  const Problem p = tasks::FindTask("goddard_rocket").make({100});
  const SolveReport sqp = SqpSolver(p).Solve();
  ASSERT_EQ(sqp.status, SolveStatus::kConverged) << sqp.reason;
  const SolveReport al = AugmentedLagrangianSolver(p).Solve();
  ASSERT_EQ(al.status, SolveStatus::kConverged) << al.reason;
  for (const SolveReport* r : {&sqp, &al}) {
    const KktResidual k = Check(p, *r, false);
    ASSERT_TRUE(k.computed) << k.reason;
    EXPECT_LT(k.error, 1e-7) << r->solver << ": dual " << k.dual << ", primal " << k.primal << ", compl " << k.complementarity;
  }
  // Still not fooled: the SQP's answer with the thrust off one stage too early is not stationary.
  SolveReport early = sqp;
  int last_on = 0;
  for (int t = 0; t < p.horizon(); ++t)
    if (early.controls(0, t) > 1e-3) last_on = t;  // the SQP leaves ~1e-7 on the bound, like Ipopt
  early.controls(0, last_on) = 0.0;
  ASSERT_TRUE(ShootingForm(p).Rollout(early.controls, early.theta, early.states));
  EXPECT_GT(Check(p, early, false).error, 1e-4);  // 5.3e-3
}

TEST(KktResidual, ADegenerateActiveSetIsFittedExactly) {
  // The Goddard rocket with t_f held: the thrust sits on its bounds over most stages and many of
  // them carry no multiplier. The semi-smooth passes of the fit then crawl (steps of 1e-9, the
  // roles changing one variable at a time) and every solver's answer read 5.4e-6 ("not
  // verified"), where the exact least squares leaves a dual residual of 1e-19; the Lawson-Hanson
  // finish reaches it, and the error is the defects' (1.2e-9).
  const Problem p = tasks::FindTask("goddard_rocket").make({});
  IpoptOptions io;
  io.optimize_parameters = false;
  const SolveReport ipopt = IpoptSolver(p, io).Solve();
  ASSERT_EQ(ipopt.status, SolveStatus::kConverged) << ipopt.reason;
  const KktResidual k = Check(p, ipopt, true);
  ASSERT_TRUE(k.computed) << k.reason;
  EXPECT_LT(k.error, 1e-7) << "dual " << k.dual << ", primal " << k.primal << ", compl " << k.complementarity;
  EXPECT_LT(k.dual, 1e-12);
  // Still not fooled: full thrust (the optimum: a bang-bang burn with t_f held) 10 % lower on the
  // first stage.
  SolveReport nudged = ipopt;
  ASSERT_NEAR(nudged.controls(0, 0), p.control_bounds(0).upper[0], 1e-6);
  nudged.controls(0, 0) *= 0.9;
  ASSERT_TRUE(ShootingForm(p).Rollout(nudged.controls, nudged.theta, nudged.states));
  EXPECT_GT(Check(p, nudged, true).error, 1e-4);  // 8e-4
}

TEST(KktResidual, AnIllConditionedOptimumIsReadAsOptimal) {
  // The quadrotor with θ free ends with two inertias on their lower bounds (1e-4): the defect
  // rows' Jacobian then has singular values near the shift of the multiplier fit, and with five
  // refinement steps the fit's bias read 1.9e-3 at the optimum that Ipopt, PDDP and PDDP-MS
  // agree on to 1e-10. Refined until its correction vanishes, the fit reads the defects (1e-8).
  const Problem p = tasks::FindTask("quadrotor").make({});
  const SolveReport pddp = PddpSolver(p).Solve();
  ASSERT_EQ(pddp.status, SolveStatus::kConverged) << pddp.reason;
  const KktResidual k = Check(p, pddp, false);
  ASSERT_TRUE(k.computed) << k.reason;
  EXPECT_LT(k.error, 1e-7) << "dual " << k.dual << ", primal " << k.primal << ", compl " << k.complementarity;
  // The same point with θ held and the first thrust 1 % off is not stationary.
  SolveReport nudged = pddp;
  nudged.controls(0, 0) *= 1.01;
  ASSERT_TRUE(ShootingForm(p).Rollout(nudged.controls, nudged.theta, nudged.states));
  EXPECT_GT(Check(p, nudged, true).error, 1e-4);
}

TEST(KktResidual, BadInputIsNamed) {
  const Problem p = tasks::MakeLqr();
  const TranscriptionForm form(p);
  const SolveReport ddp = PddpSolver(p, Ddp()).Solve();
  Matrix X = ddp.states;
  X(0, 1) = std::nan("");
  KktResidual r = ComputeKktResidual(form, X, ddp.controls, ddp.theta);
  EXPECT_FALSE(r.computed);
  EXPECT_NE(r.reason.find("not finite"), std::string::npos) << r.reason;
  EXPECT_TRUE(std::isnan(r.error));
  r = ComputeKktResidual(form, ddp.states.leftCols(2), ddp.controls, ddp.theta);
  EXPECT_FALSE(r.computed);
  EXPECT_NE(r.reason.find("X must be"), std::string::npos) << r.reason;
  KktResidualOptions bad;
  bad.active_tolerance = -1.0;
  r = ComputeKktResidual(form, ddp.states, ddp.controls, ddp.theta, bad);
  EXPECT_NE(r.reason.find("active_tolerance"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace ocp
