// Multiple-shooting DDP (PddpOptions::multiple_shooting, the -ms solvers): from a state guess
// with open gaps it closes them and reaches the single-shooting optimum (itself checked against
// the Riccati solution in pddp_test); from the rollout it is single shooting's iteration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "ddp/pddp_solver.h"
#include "ipopt/ipopt_solver.h"
#include "ocp/kkt_residual.h"
#include "problems/lqr.h"
#include "problems/pendulum.h"
#include "problems/registry.h"
#include "sqp/sqp_solver.h"

namespace ocp {
namespace {

PddpOptions MultipleShooting(PddpOptions::SecondOrder order, bool optimize_parameters) {
  PddpOptions o;
  o.second_order = order;
  o.optimize_parameters = optimize_parameters;
  o.multiple_shooting = true;
  return o;
}

// A state guess far from any rollout: x_t = a fixed wave, so every gap is open.
Matrix WaveStates(const Problem& p) {
  Matrix X(p.nx(), p.horizon() + 1);
  for (int t = 0; t <= p.horizon(); ++t)
    for (int i = 0; i < p.nx(); ++i) X(i, t) = std::sin(0.3 * t + i);
  return X;
}

double MaxGap(const Problem& p, const SolveReport& r) {
  Vector next(p.nx());
  double gap = 0.0;
  for (int t = 0; t < p.horizon(); ++t) {
    p.dynamics(t).Evaluate(r.states.col(t), r.controls.col(t), r.theta, next);
    gap = std::max(gap, (next - r.states.col(t + 1)).cwiseAbs().maxCoeff());
  }
  return gap;
}

// Single-shooting DDP, θ held: the reference most multiple-shooting answers here are held to.
SolveReport SingleShootingDdp(const Problem& p) {
  PddpOptions o;
  o.optimize_parameters = false;
  return PddpSolver(p, o).Solve();
}

TEST(MultipleShooting, LinearQuadraticClosesEveryGapInOneStep) {
  // Linear dynamics, quadratic cost: the backward pass with gaps is the exact QP, so one full
  // step lands on the optimum from any state guess, with either update.
  const Problem p = tasks::MakeLqr();
  const SolveReport reference = SingleShootingDdp(p);
  ASSERT_EQ(reference.status, SolveStatus::kConverged);
  for (auto order : {PddpOptions::SecondOrder::kFull, PddpOptions::SecondOrder::kGaussNewton})
  for (bool linear_update : {false, true}) {
    PddpOptions o = MultipleShooting(order, false);
    o.linear_update = linear_update;
    PddpSolver solver(p, o);
    const SolveReport r = solver.Solve(p.initial_controls(), p.nominal_theta(), WaveStates(p));
    ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
    EXPECT_LE(r.iterations, 2);
    EXPECT_NEAR(r.cost, reference.cost, 1e-10 * reference.cost);
    EXPECT_LE(MaxGap(p, r), 1e-12);
    EXPECT_EQ(r.max_defect, MaxGap(p, r));
    EXPECT_EQ(solver.name(), order == PddpOptions::SecondOrder::kFull ? "ddp-ms" : "ilqr-ms");
  }
}

TEST(MultipleShooting, BoundedLinearQuadraticLandsOnTheQpOptimumInOneStep) {
  // Linear dynamics, a quadratic cost and control bounds that bind over part of the horizon: a
  // convex QP, which is its own LQ subproblem. With the active set corrected against the step
  // (active_set_sweeps; automatic with the linear update) the first full step is the QP's
  // solution, the SQP's (an interior-point QP on the transcription) the independent answer.
  // Box DDP fixes each stage's active set at δx = 0, which this QP's solution does not satisfy.
  ProblemDefinition def = tasks::MakeLqr().definition();
  PddpOptions single;
  single.optimize_parameters = false;
  const SolveReport unbounded = PddpSolver(Problem(def), single).Solve();
  ASSERT_EQ(unbounded.status, SolveStatus::kConverged) << unbounded.reason;
  const double limit = 0.4 * unbounded.controls.cwiseAbs().maxCoeff();
  def.control_bounds = Bounds::Box(Vector::Constant(2, -limit), Vector::Constant(2, limit));
  def.stage_control_bounds.clear();
  const Problem p(def);
  SqpOptions so;
  so.optimize_parameters = false;
  const SolveReport sqp = SqpSolver(p, so).Solve();
  ASSERT_EQ(sqp.status, SolveStatus::kConverged) << sqp.reason;
  const int held = static_cast<int>((sqp.controls.array().abs() >= limit * (1.0 - 1e-6)).count());
  ASSERT_GT(held, 2) << "the bounds must bind for the test to mean anything";
  for (auto order : {PddpOptions::SecondOrder::kFull, PddpOptions::SecondOrder::kGaussNewton}) {
    PddpOptions o = MultipleShooting(order, false);
    o.linear_update = true;
    const SolveReport r = PddpSolver(p, o).Solve();
    ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
    EXPECT_LE(r.iterations, 2) << r.reason;
    EXPECT_NEAR(r.cost, sqp.cost, 1e-8 * sqp.cost);
    EXPECT_LT((r.controls - sqp.controls).cwiseAbs().maxCoeff(), 1e-5 * limit);
    // The same correction asked for in single shooting: the rollout of a linear model is the
    // linearised one, so its first step lands there too.
    PddpOptions s = single;
    s.second_order = order;
    s.active_set_sweeps = 20;
    const SolveReport rs = PddpSolver(p, s).Solve();
    ASSERT_EQ(rs.status, SolveStatus::kConverged) << rs.reason;
    EXPECT_LE(rs.iterations, 2) << rs.reason;
    EXPECT_NEAR(rs.cost, sqp.cost, 1e-8 * sqp.cost);
    // Box DDP's steps, for contrast: right in the end, but not in one step.
    o.active_set_sweeps = 0;
    const SolveReport box = PddpSolver(p, o).Solve();
    ASSERT_EQ(box.status, SolveStatus::kConverged) << box.reason;
    EXPECT_GT(box.iterations, r.iterations);
    EXPECT_NEAR(box.cost, sqp.cost, 1e-7 * sqp.cost);
  }
}

// Multiple shooting with the linear update (and so the bounded LQ step) in full second order
// and Gauss-Newton: each answer must converge, close its gaps to the solver's own feasibility
// test and reach the reference's cost. Returns both reports for the caller's further checks.
std::vector<SolveReport> SolveWithTheLinearUpdate(const Problem& p, bool optimize_parameters,
                                                  const SolveReport& reference) {
  std::vector<SolveReport> reports;
  for (auto order : {PddpOptions::SecondOrder::kFull, PddpOptions::SecondOrder::kGaussNewton}) {
    PddpOptions o = MultipleShooting(order, optimize_parameters);
    o.linear_update = true;
    SolveReport r = PddpSolver(p, o).Solve();
    EXPECT_EQ(r.status, SolveStatus::kConverged) << r.reason;
    EXPECT_NEAR(r.cost, reference.cost, 1e-6 * std::abs(reference.cost));
    EXPECT_LE(r.max_defect, o.feasibility_tolerance * std::max(1.0, r.states.cwiseAbs().maxCoeff()));
    reports.push_back(std::move(r));
  }
  return reports;
}

TEST(MultipleShooting, AcrobotWithTheBoundedLqStepReachesSingleShootingsOptimum) {
  // The acrobot swing-up from rest with the linear update: with the active set tested on the
  // projected step instead of the set's own, it did not settle in most iterations (498 of 500
  // took box DDP's step) and both orders stopped at max_iterations = 500 (J = 100.7 and 311.3).
  // Tested on its own step (block principal pivoting as the safeguard) it settles, and both
  // reach single-shooting DDP's optimum.
  const Problem p = tasks::FindTask("acrobot").make({});
  const SolveReport ddp = SingleShootingDdp(p);
  ASSERT_EQ(ddp.status, SolveStatus::kConverged) << ddp.reason;
  for (const SolveReport& r : SolveWithTheLinearUpdate(p, false, ddp)) {
    EXPECT_LT((r.controls - ddp.controls).cwiseAbs().maxCoeff(), 1e-4);
  }
}

TEST(MultipleShooting, CartpoleWithItsParametersFreeReachesIpoptsOptimum) {
  // PDDP's showcase: the cart-pole swing-up with the masses and the pole length co-optimised
  // (they end at their lower bounds). From the task's guess, box DDP's steps (active_set_sweeps
  // = 0) stopped at max_iterations = 500 with J ≈ 8–16 in single and multiple shooting; with the
  // bounded LQ step and the linear update both orders converge to Ipopt's optimum (J = 1.943).
  const Problem p = tasks::FindTask("cartpole").make({100});
  const SolveReport ipopt = IpoptSolver(p).Solve();
  ASSERT_EQ(ipopt.status, SolveStatus::kConverged) << ipopt.reason;
  for (const SolveReport& r : SolveWithTheLinearUpdate(p, true, ipopt)) {
    EXPECT_LT((r.theta - ipopt.theta).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST(MultipleShooting, ARiseOfJWhileTheGapsCloseIsNotConvergence) {
  // The cart-pole swing-up at T = 50 with the linear update: the last step closed gaps of
  // 1.8e-9 and raised J by 1.9e-9, and the cost-change stop, one-sided, took that for
  // convergence — both orders "converged" with the projected gradient at 6.1e-6 and a KKT error
  // of 1.0e-6 (the independent check, ocp/kkt_residual.h). It now asks |ΔJ| to be small.
  const Problem p = tasks::FindTask("cartpole").make({50});
  const SolveReport ddp = SingleShootingDdp(p);
  ASSERT_EQ(ddp.status, SolveStatus::kConverged) << ddp.reason;
  KktResidualOptions check;
  check.theta_fixed = true;
  for (const SolveReport& r : SolveWithTheLinearUpdate(p, false, ddp)) {
    EXPECT_NEAR(r.cost, ddp.cost, 1e-10 * ddp.cost);
    const KktResidual kkt = ComputeKktResidual(TranscriptionForm(p), r.states, r.controls, r.theta, check);
    ASSERT_TRUE(kkt.computed) << kkt.reason;
    EXPECT_LT(kkt.error, 1e-8) << r.reason;
  }
}

TEST(MultipleShooting, ParametersTooFromAnInfeasibleStart) {
  const Problem p = tasks::MakeLqr();
  const SolveReport reference = PddpSolver(p).Solve();
  ASSERT_EQ(reference.status, SolveStatus::kConverged);
  PddpSolver solver(p, MultipleShooting(PddpOptions::SecondOrder::kFull, true));
  const SolveReport r = solver.Solve(p.initial_controls(), p.nominal_theta(), WaveStates(p));
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
  EXPECT_EQ(solver.name(), "pddp-ms");
  EXPECT_NEAR(r.cost, reference.cost, 1e-8 * reference.cost);
  EXPECT_LE((r.theta - reference.theta).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LE(MaxGap(p, r), 1e-9);
}

TEST(MultipleShooting, FromTheRolloutItIsSingleShooting) {
  // No gap to close: the same iterates as single shooting, up to the round-off of the gaps.
  const Problem p = tasks::MakePendulum();
  const SolveReport ss = SingleShootingDdp(p);
  const SolveReport ms = PddpSolver(p, MultipleShooting(PddpOptions::SecondOrder::kFull, false)).Solve();
  ASSERT_EQ(ss.status, SolveStatus::kConverged);
  ASSERT_EQ(ms.status, SolveStatus::kConverged) << ms.reason;
  EXPECT_EQ(ms.iterations, ss.iterations);
  EXPECT_NEAR(ms.cost, ss.cost, 1e-10 * ss.cost);
}

TEST(MultipleShooting, SwingUpFromAStateGuessAgreesWithIpopt) {
  // The pendulum swing-up from a straight line in state space (hanging to upright), which no
  // control sequence rolls out. With the linear update the gaps close gradually and the optimum
  // is Ipopt's from the same guess (the feasibility-driven update closes every gap at its first
  // full step, which forgets the guess: measured, it ends in another local minimum).
  const Problem p = tasks::MakePendulum();
  Matrix X(p.nx(), p.horizon() + 1);
  for (int t = 0; t <= p.horizon(); ++t) {
    X(0, t) = M_PI * t / p.horizon();
    X(1, t) = M_PI / (p.horizon() * p.time_step());
  }
  IpoptOptions io;
  io.optimize_parameters = false;
  const SolveReport ipopt = IpoptSolver(p, io).Solve(p.initial_controls(), p.nominal_theta(), X);
  ASSERT_EQ(ipopt.status, SolveStatus::kConverged) << ipopt.reason;
  for (auto order : {PddpOptions::SecondOrder::kFull, PddpOptions::SecondOrder::kGaussNewton}) {
    PddpOptions o = MultipleShooting(order, false);
    o.linear_update = true;
    const SolveReport r = PddpSolver(p, o).Solve(p.initial_controls(), p.nominal_theta(), X);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
    EXPECT_NEAR(r.cost, ipopt.cost, 1e-6 * ipopt.cost);
    // Closed to the solver's own test: feasibility_tolerance relative to the largest state (π here).
    EXPECT_LE(r.max_defect, o.feasibility_tolerance * std::max(1.0, r.states.cwiseAbs().maxCoeff()));
  }
}

TEST(MultipleShooting, LinearUpdateThatStallsWithGapsOpenGivesWayToTheFeasibilityDrivenOne) {
  // The cart-pole swing-up at T = 80 with the linear update and box DDP's steps: the filter
  // accepted h-type steps while J rose, until the line search failed at μ = 1e11 with gaps open
  // (numerical failure at J = 17.28). The feasibility-driven rollout closes the gaps and the
  // solve reaches DDP's optimum. (With the bounded LQ step, the default, the linear update
  // converges here on its own, in 55 iterations.)
  const Problem p = tasks::FindTask("cartpole").make({80});
  const SolveReport ddp = SingleShootingDdp(p);
  ASSERT_EQ(ddp.status, SolveStatus::kConverged) << ddp.reason;
  PddpOptions o = MultipleShooting(PddpOptions::SecondOrder::kFull, false);
  o.linear_update = true;
  o.active_set_sweeps = 0;
  const SolveReport r = PddpSolver(p, o).Solve();
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
  EXPECT_NE(r.reason.find("the feasibility-driven update"), std::string::npos) << r.reason;
  EXPECT_NEAR(r.cost, ddp.cost, 1e-6 * ddp.cost);
  EXPECT_LE(r.max_defect, 1e-9);
}

TEST(MultipleShooting, RejectsAStateGuessOfTheWrongSize) {
  const Problem p = tasks::MakeLqr();
  PddpSolver solver(p, MultipleShooting(PddpOptions::SecondOrder::kFull, false));
  const SolveReport r = solver.Solve(p.initial_controls(), p.nominal_theta(), Matrix::Zero(p.nx(), p.horizon()));
  EXPECT_EQ(r.status, SolveStatus::kInvalidProblem);
  EXPECT_NE(r.reason.find("nx x (T+1)"), std::string::npos) << r.reason;
  Matrix bad = WaveStates(p);
  bad(1, 3) = std::nan("");
  EXPECT_EQ(solver.Solve(p.initial_controls(), p.nominal_theta(), bad).status, SolveStatus::kInvalidProblem);
}

}  // namespace
}  // namespace ocp
