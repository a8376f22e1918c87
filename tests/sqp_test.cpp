// The sparse SQP against independent answers: DDP's (Riccati) LQR optimum, DDP's and Ipopt's
// swing-up optima from the same start, parameter recovery, bad input as statuses.
#include "sqp/sqp_solver.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ddp/pddp_solver.h"
#include "ipopt/ipopt_solver.h"
#include "black_box_fixture.h"
#include "estimation_fixtures.h"
#include "ocp/autodiff.h"
#include "ocp/free_final_time.h"
#include "problems/hang_glider.h"
#include "problems/lqr.h"
#include "problems/pendulum.h"
#include "problems/quadratic_costs.h"
#include "problems/registry.h"
#include "problems/switched_lq.h"

namespace ocp {
namespace {

SqpOptions FixedTheta() {
  SqpOptions o;
  o.optimize_parameters = false;
  o.tolerance = 1e-10;
  return o;
}
PddpOptions Ddp() {
  PddpOptions o;
  o.optimize_parameters = false;
  return o;
}

TEST(Sqp, LqrReachesTheDdpRiccatiOptimum) {
  const Problem p = tasks::MakeLqr();
  const SolveReport ddp = PddpSolver(p, Ddp()).Solve();
  const SolveReport r = SqpSolver(p, FixedTheta()).Solve();
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.FullReport();
  EXPECT_NEAR(r.cost, ddp.cost, 1e-8 * ddp.cost);
  EXPECT_LT((r.controls - ddp.controls).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(r.max_defect, 1e-9);
  EXPECT_EQ(r.theta, p.nominal_theta());
  std::printf("lqr: SQP %d iterations\n", r.iterations);
}

TEST(Sqp, SwingUpsAgreeWithDdpAndIpoptFromTheSameStart) {
  for (const std::string task : {"pendulum", "cartpole", "quadrotor", "acrobot"}) {
    const Problem p = tasks::FindTask(task).make({});
    const SolveReport ddp = PddpSolver(p, Ddp()).Solve();
    IpoptOptions io;
    io.optimize_parameters = false;
    io.tolerance = 1e-10;
    const SolveReport ipopt = IpoptSolver(p, io).Solve();
    const SolveReport sqp = SqpSolver(p, FixedTheta()).Solve();
    ASSERT_EQ(sqp.status, SolveStatus::kConverged) << task << "\n" << sqp.FullReport();
    std::printf("%s: DDP %.10f (%d it), Ipopt %.10f (%d it), SQP %.10f (%d it)\n", task.c_str(), ddp.cost,
                ddp.iterations, ipopt.cost, ipopt.iterations, sqp.cost, sqp.iterations);
    EXPECT_NEAR(sqp.cost, ddp.cost, 1e-6 * ddp.cost) << task;
    EXPECT_NEAR(sqp.cost, ipopt.cost, 1e-6 * ipopt.cost) << task;
    EXPECT_LE(sqp.max_bound_violation, 0.0) << task;
    EXPECT_LT(sqp.max_defect, 1e-8) << task;
  }
}

// A model with first derivatives only: the SQP's Hessian leaves out the defects' second-order
// terms (constrained Gauss-Newton), says so, and reaches the exact-Hessian optimum.
TEST(Sqp, FirstOrderOnlyModelGetsTheGaussNewtonHessian) {
  testing_fixtures::ExpectGaussNewtonHessianReachesTheExactOptimum(
      [](const Problem& p) { return SqpSolver(p, FixedTheta()).Solve(); });
}

TEST(Sqp, RecoversPendulumParametersFromNoiselessStates) {
  const Vector theta_true = (Vector(3) << 1.0, 1.0, 0.1).finished();
  const Problem problem = testing_fixtures::PendulumEstimation(theta_true, (Vector(3) << 1.4, 0.8, 0.3).finished());
  SqpOptions o;
  o.tolerance = 1e-12;
  const SolveReport r = SqpSolver(problem, o).Solve();
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.FullReport();
  EXPECT_LT(((r.theta - theta_true).array() / theta_true.array()).abs().maxCoeff(), 1e-6) << r.theta.transpose();
}

// θ = t1 is a decision variable here and the start is far from feasible in cost (the second mode
// is unstable): this is the test of the filter's infeasibility ceiling θ_max, which must be set once
// at the start (it was re-set each iteration while the filter was empty, and the SQP diverged).
TEST(Sqp, SwitchedLqReachesThePublishedSwitchTimeAndAgreesWithPddp) {
  const tasks::SwitchedLqConstants c;
  const Problem p = tasks::MakeSwitchedLq({200});
  SqpOptions o;
  o.tolerance = 1e-10;
  const SolveReport sqp = SqpSolver(p, o).Solve();
  const SolveReport pddp = PddpSolver(p).Solve();
  ASSERT_EQ(sqp.status, SolveStatus::kConverged) << sqp.reason;
  ASSERT_EQ(pddp.status, SolveStatus::kConverged) << pddp.reason;
  EXPECT_NEAR(sqp.theta[0], c.reference_switch_time, 1e-3);
  EXPECT_NEAR(sqp.cost, c.reference_cost, 1e-3 * c.reference_cost);
  EXPECT_NEAR(sqp.theta[0], pddp.theta[0], 1e-6);
  EXPECT_NEAR(sqp.cost, pddp.cost, 1e-6 * pddp.cost);
}

// The acrobot swing-up at T = 150 from rest: within a dozen iterations the multipliers grow with
// the nonconvex Hessian (dual infeasibility ~1e6) and the QP or line search fails. A restart
// (multipliers and filter reset at the current iterate), or the feasibility restoration that
// comes first by default, carries the SQP on to the optimum that DDP and Ipopt reach.
TEST(Sqp, RestartOrRestorationRecoversTheAcrobotSwingUpThatDdpAndIpoptReach) {
  tasks::TaskOptions options;
  options.horizon = 150;
  const Problem p = tasks::FindTask("acrobot").make(options);
  SqpOptions neither = FixedTheta();
  neither.max_restarts = 0;
  neither.max_restorations = 0;
  const SolveReport failed = SqpSolver(p, neither).Solve();
  EXPECT_EQ(failed.status, SolveStatus::kNumericalFailure) << failed.reason;
  SqpOptions restarts_only = FixedTheta();
  restarts_only.max_restorations = 0;
  const SolveReport restarted = SqpSolver(p, restarts_only).Solve();
  ASSERT_EQ(restarted.status, SolveStatus::kConverged) << restarted.FullReport();
  EXPECT_NE(restarted.reason.find("restart"), std::string::npos) << restarted.reason;
  const SolveReport sqp = SqpSolver(p, FixedTheta()).Solve();
  ASSERT_EQ(sqp.status, SolveStatus::kConverged) << sqp.FullReport();
  const SolveReport ddp = PddpSolver(p, Ddp()).Solve();
  ASSERT_EQ(ddp.status, SolveStatus::kConverged) << ddp.reason;
  IpoptOptions io;
  io.optimize_parameters = false;
  io.tolerance = 1e-10;
  const SolveReport ipopt = IpoptSolver(p, io).Solve();
  ASSERT_EQ(ipopt.status, SolveStatus::kConverged) << ipopt.reason;
  std::printf("acrobot T=150: SQP %.10f (%d it, %s), restarts only %.10f (%d it), DDP %.10f, Ipopt %.10f\n", sqp.cost,
              sqp.iterations, sqp.reason.c_str(), restarted.cost, restarted.iterations, ddp.cost, ipopt.cost);
  for (const SolveReport* r : {&sqp, &restarted}) {
    EXPECT_NEAR(r->cost, ddp.cost, 1e-6 * ddp.cost);
    EXPECT_NEAR(r->cost, ipopt.cost, 1e-6 * ipopt.cost);
    EXPECT_LT((r->controls - ddp.controls).cwiseAbs().maxCoeff(), 1e-3);
    EXPECT_LT(r->max_defect, 1e-8);
  }
}

// The acrobot at T = 100 from rest: a full step raises ‖c‖∞ from 0.95 to 241 (accepted by the
// filter on a lower f), after which every step is rejected, and restarts (multipliers and filter
// reset) did not recover: numerical failure at J = 60.9. The feasibility restoration phase
// (least-distance Newton steps onto c = 0) takes it back to near-feasibility, and the SQP then
// reaches Ipopt's optimum.
TEST(Sqp, FeasibilityRestorationRecoversTheAcrobotAtT100) {
  const Problem p = tasks::FindTask("acrobot").make({100});
  SqpOptions no_restoration = FixedTheta();
  no_restoration.max_restorations = 0;
  const SolveReport failed = SqpSolver(p, no_restoration).Solve();
  EXPECT_EQ(failed.status, SolveStatus::kNumericalFailure) << failed.reason;
  const SolveReport sqp = SqpSolver(p, FixedTheta()).Solve();
  ASSERT_EQ(sqp.status, SolveStatus::kConverged) << sqp.FullReport();
  EXPECT_NE(sqp.reason.find("feasibility restorations: 1"), std::string::npos) << sqp.reason;
  IpoptOptions io;
  io.optimize_parameters = false;
  io.tolerance = 1e-10;
  const SolveReport ipopt = IpoptSolver(p, io).Solve();
  ASSERT_EQ(ipopt.status, SolveStatus::kConverged) << ipopt.reason;
  EXPECT_NEAR(sqp.cost, ipopt.cost, 1e-6 * ipopt.cost);
  EXPECT_LT(sqp.max_defect, 1e-8);
}

TEST(Sqp, AFailedQpNamesWhereItsResidualsAreLargest) {
  // One interior-point iteration per QP cannot converge; the reason says where each residual is
  // largest, by the problem's names, instead of raw numbers alone.
  const Problem p = tasks::FindTask("bryson_denham").make({});
  SqpOptions o;
  o.max_qp_iterations = 2;
  o.max_restarts = 0;
  const SolveReport r = SqpSolver(p, o).Solve();
  ASSERT_EQ(r.status, SolveStatus::kNumericalFailure) << r.reason;
  EXPECT_NE(r.reason.find("QP subproblem did not converge"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("dual residual"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("(largest: control 'acceleration [-]' at stage"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("bound of state 'position [-]' at stage"), std::string::npos) << r.reason;
}

// The hang glider at T = 50 with one RK4 step per stage (its task takes two since): the SQP's
// steps ran into the integration error's spurious range, and a QP's iterate became NaN, which
// its residual maxima read as 0 ("primal residual 0, ..., mean complementarity -nan"). A
// non-finite QP iterate is now a failure that says so, with no NaN in the reason.
TEST(Sqp, ANonFiniteQpIterateIsNamedNotReadAsZeroResiduals) {
  ProblemDefinition def = tasks::MakeHangGlider({50}).definition();
  def.stages = FreeFinalTimeStages(tasks::HangGliderDynamics{}, Integrator::kRK4, 50, 1);
  const SolveReport r = SqpSolver(Problem(def)).Solve();
  ASSERT_NE(r.status, SolveStatus::kConverged) << r.reason;
  EXPECT_EQ(r.reason.find("nan"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("non-finite"), std::string::npos) << r.reason;
  // Its own discretisation: converged, at Ipopt's optimum (reference_problems_test.cpp).
  const SolveReport task = SqpSolver(tasks::MakeHangGlider({50})).Solve();
  EXPECT_EQ(task.status, SolveStatus::kConverged) << task.reason;
}

TEST(Sqp, AFailureAtAKktPointIsJudgedByTheTranscriptionsKktError) {
  // lift_cruise_landing with the mode durations held: the line search fails after three restarts
  // at the optimum (J within 8e-8 of Ipopt's with θ held), the SQP's stationarity with the
  // restarts' multipliers 6.5; the independent check finds the point optimal (1.4e-8).
  const Problem p = tasks::FindTask("lift_cruise_landing").make({});
  SqpOptions o;
  o.optimize_parameters = false;
  const SolveReport r = SqpSolver(p, o).Solve();
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
  EXPECT_NE(r.reason.find("the transcription's KKT error"), std::string::npos) << r.reason;
  EXPECT_GT(r.stationarity, 1e-3) << "the case this test is about (its own measure not small)";
  IpoptOptions io;
  io.optimize_parameters = false;
  const SolveReport ipopt = IpoptSolver(p, io).Solve();
  ASSERT_EQ(ipopt.status, SolveStatus::kConverged) << ipopt.reason;
  EXPECT_NEAR(r.cost, ipopt.cost, 1e-6 * ipopt.cost);
  // Without the certificate it is the failure it was; a failure away from a KKT point (the hang
  // glider with t_f held at its guess, where the SQP runs off) stays one and says how far it is.
  o.kkt_certification_tolerance = 0.0;
  EXPECT_EQ(SqpSolver(p, o).Solve().status, SolveStatus::kNumericalFailure);
  SqpOptions held;
  held.optimize_parameters = false;
  const SolveReport glider = SqpSolver(tasks::MakeHangGlider({}), held).Solve();
  ASSERT_EQ(glider.status, SolveStatus::kNumericalFailure) << glider.reason;
  EXPECT_NE(glider.reason.find("the transcription's KKT error"), std::string::npos) << glider.reason;
  o.kkt_certification_tolerance = -1.0;
  EXPECT_EQ(SqpSolver(p, o).Solve().status, SolveStatus::kInvalidOptions);
}

TEST(Sqp, BadInputBecomesAStatus) {
  const Problem p = tasks::MakePendulum({20});
  EXPECT_EQ(SqpSolver(p).Solve(Matrix::Constant(1, 20, NAN), p.nominal_theta()).status, SolveStatus::kInvalidProblem);
  SqpOptions bad;
  bad.bound_push = 0.7;
  const SolveReport r = SqpSolver(p, bad).Solve();
  EXPECT_EQ(r.status, SolveStatus::kInvalidOptions);
  EXPECT_NE(r.reason.find("bound_push"), std::string::npos);
  SqpOptions no_restoration_steps;
  no_restoration_steps.max_restoration_iterations = 0;
  const SolveReport named = SqpSolver(p, no_restoration_steps).Solve();
  EXPECT_EQ(named.status, SolveStatus::kInvalidOptions);
  EXPECT_NE(named.reason.find("max_restoration_iterations"), std::string::npos) << named.reason;
  SqpOptions infinite;  // "converged" after 0 iterations before
  infinite.tolerance = INFINITY;
  EXPECT_EQ(SqpSolver(p, infinite).Solve().status, SolveStatus::kInvalidOptions);
  // Unreachable state bounds: no crash, not "converged".
  ProblemDefinition def = p.definition();
  def.state_bounds = Bounds::Box((Vector(2) << 3.0, -INFINITY).finished(), (Vector(2) << INFINITY, INFINITY).finished());
  SqpOptions quick;
  quick.max_iterations = 100;
  quick.optimize_parameters = false;
  const SolveReport infeasible = SqpSolver(Problem(def), quick).Solve();
  EXPECT_NE(infeasible.status, SolveStatus::kConverged) << infeasible.reason;
  EXPECT_FALSE(infeasible.reason.empty());
}

}  // namespace
}  // namespace ocp
