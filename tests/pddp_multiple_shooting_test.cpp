// Multiple-shooting DDP (PddpOptions::multiple_shooting, the -ms solvers): from a state guess
// with open gaps it closes them and reaches the single-shooting optimum (itself checked against
// the Riccati solution in pddp_test); from the rollout it is single shooting's iteration.
#include <gtest/gtest.h>

#include <cmath>

#include "ddp/pddp_solver.h"
#include "ipopt/ipopt_solver.h"
#include "problems/lqr.h"
#include "problems/pendulum.h"
#include "problems/registry.h"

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

TEST(MultipleShooting, LinearQuadraticClosesEveryGapInOneStep) {
  // Linear dynamics, quadratic cost: the backward pass with gaps is the exact QP, so one full
  // step lands on the optimum from any state guess, with either update.
  const Problem p = tasks::MakeLqr();
  PddpOptions single;
  single.optimize_parameters = false;
  const SolveReport reference = PddpSolver(p, single).Solve();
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
  PddpOptions single;
  single.optimize_parameters = false;
  const SolveReport ss = PddpSolver(p, single).Solve();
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
    EXPECT_LE(r.max_defect, 1e-9);
  }
}

TEST(MultipleShooting, LinearUpdateThatStallsWithGapsOpenGivesWayToTheFeasibilityDrivenOne) {
  // The cart-pole swing-up at T = 80 with the linear update: the filter accepted h-type steps
  // while J rose, until the line search failed at μ = 1e11 with gaps open (numerical failure at
  // J = 17.28). The feasibility-driven rollout closes the gaps and the solve reaches DDP's optimum.
  const Problem p = tasks::FindTask("cartpole").make({80});
  PddpOptions single;
  single.optimize_parameters = false;
  const SolveReport ddp = PddpSolver(p, single).Solve();
  ASSERT_EQ(ddp.status, SolveStatus::kConverged) << ddp.reason;
  PddpOptions o = MultipleShooting(PddpOptions::SecondOrder::kFull, false);
  o.linear_update = true;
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
