// Ipopt on the transcription form against independent answers: the Riccati optimum, DDP's
// swing-up optima, parameter recovery from noiseless data, and bad input as statuses.
#include "ipopt/ipopt_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ddp/pddp_solver.h"
#include "black_box_fixture.h"
#include "estimation_fixtures.h"
#include "ocp/autodiff.h"
#include "problems/lqr.h"
#include "problems/pendulum.h"
#include "problems/quadratic_costs.h"
#include "problems/registry.h"
#include "problems/switched_lq.h"
#include "solver_registry.h"

namespace ocp {
namespace {

IpoptOptions FixedTheta() {
  IpoptOptions o;
  o.optimize_parameters = false;
  o.tolerance = 1e-10;
  return o;
}
PddpOptions Ddp() {
  PddpOptions o;
  o.optimize_parameters = false;
  return o;
}

TEST(Ipopt, LqrReachesTheDdpRiccatiOptimum) {
  // DDP solves the LQR exactly in one step (checked against the Riccati recursion in
  // pddp_test); Ipopt must reach the same cost and controls.
  const Problem p = tasks::MakeLqr();
  const SolveReport ddp = PddpSolver(p, Ddp()).Solve();
  ASSERT_EQ(ddp.status, SolveStatus::kConverged);
  const SolveReport r = IpoptSolver(p, FixedTheta()).Solve();
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
  EXPECT_NEAR(r.cost, ddp.cost, 1e-8 * ddp.cost);
  EXPECT_LT((r.controls - ddp.controls).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(r.max_defect, 1e-9);
  EXPECT_EQ(r.theta, p.nominal_theta());
}

TEST(Ipopt, SwingUpsAgreeWithDdpFromTheSameStart) {
  for (const std::string task : {"pendulum", "cartpole", "acrobot"}) {
    const Problem p = tasks::FindTask(task).make({});
    const SolveReport ddp = PddpSolver(p, Ddp()).Solve();
    const SolveReport ipopt = IpoptSolver(p, FixedTheta()).Solve();
    ASSERT_EQ(ddp.status, SolveStatus::kConverged) << task;
    ASSERT_EQ(ipopt.status, SolveStatus::kConverged) << task << ": " << ipopt.reason;
    std::printf("%s: DDP %.10f (%d it), Ipopt %.10f (%d it)\n", task.c_str(), ddp.cost, ddp.iterations, ipopt.cost,
                ipopt.iterations);
    EXPECT_NEAR(ipopt.cost, ddp.cost, 1e-6 * ddp.cost) << task;
    // On the bounds, or within Ipopt's bound_relax_factor (1e-8 relative to the bound) where
    // projecting on them would open the defects (see IpoptSolver).
    const double bound_scale = std::max(1.0, p.control_bounds(0).upper.cwiseAbs().maxCoeff());
    EXPECT_LE(ipopt.max_bound_violation, 1e-8 * bound_scale) << task;
    EXPECT_LT(ipopt.max_defect, 1e-7) << task;  // Ipopt stops once its scaled error is below tol
  }
}

TEST(Ipopt, ConvergedPointKeepsItsConstraintsWithParametersAtBounds) {
  // Cart-pole with θ free: the optimum has θ at its lower bounds (0.1, 0.01, 0.05), where the
  // defects are sensitive to θ. Ipopt's own projection of its final iterate onto the original
  // bounds had opened a defect of 2.8e-6 at a Solve_Succeeded (constr_viol_tol 1e-8).
  const Problem p = tasks::FindTask("cartpole").make({100});
  IpoptOptions o;
  const SolveReport r = IpoptSolver(p, o).Solve();
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
  EXPECT_LE(r.max_defect, o.constraint_tolerance);
  EXPECT_LE(r.max_bound_violation, 1e-8);  // bound_relax_factor · max(1, |θ_lo|)
  EXPECT_NEAR(r.cost, 1.942977, 1e-6);
  EXPECT_LT((r.theta - p.theta_bounds().lower).cwiseAbs().maxCoeff(), 1e-7);
}

// A model with first derivatives only (a physics engine's): the Lagrangian Hessian leaves out its
// defects' second-order terms (constrained Gauss-Newton), says so, and reaches the optimum of the
// exact-Hessian solve — exactly on the LQR (linear dynamics), to the tolerance on a swing-up.
TEST(Ipopt, FirstOrderOnlyModelGetsTheGaussNewtonHessian) {
  testing_fixtures::ExpectGaussNewtonHessianReachesTheExactOptimum(
      [](const Problem& p) { return IpoptSolver(p, FixedTheta()).Solve(); });
}

TEST(Ipopt, RecoversPendulumParametersFromNoiselessStates) {
  const Vector theta_true = (Vector(3) << 1.0, 1.0, 0.1).finished();
  const Problem problem = testing_fixtures::PendulumEstimation(theta_true, (Vector(3) << 1.4, 0.8, 0.3).finished());
  IpoptOptions o;
  o.tolerance = 1e-12;
  const SolveReport r = IpoptSolver(problem, o).Solve();
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
  EXPECT_LT(((r.theta - theta_true).array() / theta_true.array()).abs().maxCoeff(), 1e-6) << r.theta.transpose();
}

TEST(Ipopt, ATinyStepAtAKktPointIsJudgedByTheTranscriptionsKktError) {
  // The steering problem with t_f held at its guess is a feasibility problem (J = t_f constant):
  // Ipopt stops on a tiny search direction after 169 iterations, its dual infeasibility 2e-6,
  // which it calls a failure; the independent check finds the point feasible and stationary.
  const Problem p = tasks::FindTask("steering").make({});
  IpoptOptions o;
  o.optimize_parameters = false;
  const SolveReport r = IpoptSolver(p, o).Solve();
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
  EXPECT_NE(r.reason.find("search direction"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("the transcription's KKT error"), std::string::npos) << r.reason;
  EXPECT_LT(r.max_defect, 1e-8);
  o.kkt_certification_tolerance = 0.0;
  EXPECT_EQ(IpoptSolver(p, o).Solve().status, SolveStatus::kNumericalFailure);
  o.kkt_certification_tolerance = -1.0;
  EXPECT_EQ(IpoptSolver(p, o).Solve().status, SolveStatus::kInvalidOptions);
}

TEST(Ipopt, BadInputBecomesAStatus) {
  const Problem p = tasks::MakePendulum({20});
  SolveReport r = IpoptSolver(p).Solve(Matrix::Constant(1, 20, NAN), p.nominal_theta());
  EXPECT_EQ(r.status, SolveStatus::kInvalidProblem);
  IpoptOptions bad;
  bad.mu_strategy = "fastest";
  r = IpoptSolver(p, bad).Solve();
  EXPECT_EQ(r.status, SolveStatus::kInvalidOptions);
  EXPECT_NE(r.reason.find("mu_strategy"), std::string::npos);
  IpoptOptions unknown;
  unknown.string_options = {{"no_such_option", "yes"}};
  EXPECT_EQ(IpoptSolver(p, unknown).Solve().status, SolveStatus::kInvalidOptions);
  // A value Ipopt rejects is named, not replaced by Ipopt's default (this ran MUMPS, "converged"):
  // by IsValid for the named fields, by Ipopt's setter for the pass-through options.
  IpoptOptions bogus;
  bogus.linear_solver = "bogus";
  r = IpoptSolver(p, bogus).Solve();
  EXPECT_EQ(r.status, SolveStatus::kInvalidOptions) << r.reason;
  EXPECT_NE(r.reason.find("linear_solver 'bogus'"), std::string::npos) << r.reason;
  IpoptOptions bogus_passed;
  bogus_passed.string_options = {{"nlp_scaling_method", "bogus"}};
  r = IpoptSolver(p, bogus_passed).Solve();
  EXPECT_EQ(r.status, SolveStatus::kInvalidOptions) << r.reason;
  EXPECT_NE(r.reason.find("nlp_scaling_method = bogus"), std::string::npos) << r.reason;
  IpoptOptions infinite;
  infinite.acceptable_tolerance = INFINITY;
  EXPECT_EQ(IpoptSolver(p, infinite).Solve().status, SolveStatus::kInvalidOptions);

  // States that the torque limit cannot reach: φ ≥ 3 from the very first step.
  ProblemDefinition def = p.definition();
  def.state_bounds = Bounds::Box((Vector(2) << 3.0, -INFINITY).finished(), (Vector(2) << INFINITY, INFINITY).finished());
  IpoptOptions quick;
  quick.max_iterations = 200;
  quick.optimize_parameters = false;
  r = IpoptSolver(Problem(def), quick).Solve();
  EXPECT_FALSE(r.status == SolveStatus::kConverged) << r.reason;
  EXPECT_FALSE(r.reason.empty());
}

}  // namespace
}  // namespace ocp

namespace ocp {
namespace {

// Any option of Ipopt's own reaches Ipopt by its name, typed as Ipopt registers it; an unknown
// name or a value of the wrong type is an error naming it, and Ipopt's range check a status.
TEST(Ipopt, TakesIpoptsOwnOptionsByName) {
  const Problem p = tasks::MakePendulum({40});
  const SolveReport limited = RunSolver("ipopt-fixed-theta", p, {{"max_iter", "2"}});  // integer
  EXPECT_EQ(limited.status, SolveStatus::kMaxIterations) << limited.reason;
  EXPECT_EQ(limited.iterations, 2);
  const SolveReport unscaled = RunSolver("ipopt-fixed-theta", p, {{"nlp_scaling_method", "none"}, {"mu_init", "1e-3"}});
  EXPECT_EQ(unscaled.status, SolveStatus::kConverged) << unscaled.reason;
  const SolveReport negative = RunSolver("ipopt-fixed-theta", p, {{"mu_init", "-1"}});  // Ipopt: mu_init > 0
  EXPECT_EQ(negative.status, SolveStatus::kInvalidOptions);
  EXPECT_NE(negative.reason.find("mu_init"), std::string::npos) << negative.reason;
  auto error = [&](const SolverSettings& settings) {
    try {
      ValidateSolverSettings("ipopt", settings);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error({{"mu_init", "small"}}).find("ipopt.mu_init: 'small' is not a number"), std::string::npos);
  EXPECT_NE(error({{"max_soc", "1.5"}}).find("ipopt.max_soc: '1.5' is not an integer"), std::string::npos);
  EXPECT_NE(error({{"mu_inti", "1e-3"}}).find("unknown option 'mu_inti' for solver ipopt"), std::string::npos);
  EXPECT_EQ(error({{"tolerance", "1e-9"}, {"bound_push", "1e-6"}}), "");
}

TEST(Ipopt, SwitchedLqAgreesWithPddpAndThePublishedOptimum) {
  const tasks::SwitchedLqConstants c;
  const Problem p = tasks::MakeSwitchedLq({200});
  IpoptOptions o;
  o.tolerance = 1e-10;
  const SolveReport ipopt = IpoptSolver(p, o).Solve();
  const SolveReport pddp = PddpSolver(p).Solve();
  ASSERT_EQ(ipopt.status, SolveStatus::kConverged) << ipopt.reason;
  ASSERT_EQ(pddp.status, SolveStatus::kConverged);
  EXPECT_NEAR(ipopt.theta[0], c.reference_switch_time, 1e-3);
  EXPECT_NEAR(ipopt.cost, c.reference_cost, 1e-3 * c.reference_cost);
  EXPECT_NEAR(ipopt.theta[0], pddp.theta[0], 1e-6);
  EXPECT_NEAR(ipopt.cost, pddp.cost, 1e-6 * pddp.cost);
}

}  // namespace
}  // namespace ocp
