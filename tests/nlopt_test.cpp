// The NLopt baselines (reduced-space SLSQP / L-BFGS / MMA and the bilevel outer loop) against
// PDDP's optimum on problems with parameters in the dynamics and a preference in the cost, the
// envelope gradient of the bilevel loop against finite differences of J*(θ), parameter recovery
// from noiseless data, and NLopt failures reaching the report as statuses.
#include <gtest/gtest.h>

#include <cmath>

#include "ddp/pddp_solver.h"
#include "estimation_fixtures.h"
#include "nlopt/bilevel_solver.h"
#include "nlopt/reduced_space_solver.h"
#include "ocp/autodiff.h"
#include "problems/registry.h"
#include "problems/steering.h"

namespace ocp {
namespace {

// 1-D double integrator of mass θ to the origin; heavier is cheaper to stop per unit force but
// the cost prefers m = 1.5: an interior optimum in θ.
struct MassDoubleIntegrator {
  static constexpr int kNx = 2, kNu = 1, kNp = 1;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0] / p[0];
  }
};
struct QuadraticEffort {
  static constexpr int kNx = 2, kNu = 1, kNp = 1;
  double dt;
  template <class T>
  T operator()(const T* x, const T* u, const T*) const {
    return 0.5 * dt * (x[0] * x[0] + x[1] * x[1] + 0.5 * u[0] * u[0]);
  }
};
// Φ = ½ 10 ‖x‖² + ½ κ (θ − θ_preferred)².
struct TerminalWithPreference {
  static constexpr int kNx = 2, kNp = 1;
  double preferred, weight;
  template <class T>
  T operator()(const T* x, const T* p) const {
    const T d = p[0] - preferred;
    return 5.0 * (x[0] * x[0] + x[1] * x[1]) + 0.5 * weight * d * d;
  }
};
Problem LqrWithPreferredMass() {
  const double dt = 0.1;
  ProblemDefinition def;
  def.name = "lqr_preferred_mass";
  def.stages.assign(30, {MakeDiscretizedDynamics(MassDoubleIntegrator{}, Integrator::kRK4, dt),
                         MakeAutoDiffStageCost(QuadraticEffort{dt})});
  def.terminal_cost = MakeAutoDiffTerminalCost(TerminalWithPreference{1.5, 1.0});
  def.x0 = (Vector(2) << 1.0, 0.0).finished();
  def.theta = Vector::Constant(1, 1.0);
  def.theta_bounds = Bounds::Box(Vector::Constant(1, 0.2), Vector::Constant(1, 5.0));
  // Loose (inactive) control bounds: MMA builds its asymptotes from the bounds' range and crawls
  // on unbounded variables.
  def.control_bounds = Bounds::Box(Vector::Constant(1, -5.0), Vector::Constant(1, 5.0));
  def.time_step = dt;
  return Problem(def);
}

// Pendulum of length θ (m = 1, b = 0.1) brought from φ = 0.5 to rest at 0 with |u| ≤ 1 (active
// at the start), the cost preferring l = 0.8.
struct PendulumOfLength {
  static constexpr int kNx = 2, kNu = 1, kNp = 1;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    using std::sin;
    xdot[0] = x[1];
    xdot[1] = (u[0] - 0.1 * x[1]) / (p[0] * p[0]) - (9.81 / p[0]) * sin(x[0]);
  }
};
Problem PendulumWithPreferredLength() {
  const double dt = 0.05;
  ProblemDefinition def;
  def.name = "pendulum_preferred_length";
  def.stages.assign(60, {MakeDiscretizedDynamics(PendulumOfLength{}, Integrator::kRK4, dt),
                         MakeAutoDiffStageCost(QuadraticEffort{dt})});
  def.terminal_cost = MakeAutoDiffTerminalCost(TerminalWithPreference{0.8, 2.0});
  def.x0 = (Vector(2) << 0.5, 0.0).finished();
  def.theta = Vector::Constant(1, 1.2);
  def.theta_bounds = Bounds::Box(Vector::Constant(1, 0.3), Vector::Constant(1, 3.0));
  def.control_bounds = Bounds::Box(Vector::Constant(1, -1.0), Vector::Constant(1, 1.0));
  def.time_step = dt;
  return Problem(def);
}

std::vector<SolveReport> AllNloptVariants(const Problem& p) {
  std::vector<SolveReport> reports;
  for (auto algorithm : {NloptReducedOptions::Algorithm::kSlsqp, NloptReducedOptions::Algorithm::kLbfgs,
                         NloptReducedOptions::Algorithm::kMma}) {
    NloptReducedOptions o;
    o.algorithm = algorithm;
    reports.push_back(NloptReducedSolver(p, o).Solve());
  }
  for (auto outer : {BilevelOptions::Outer::kLbfgs, BilevelOptions::Outer::kSlsqp, BilevelOptions::Outer::kBobyqa}) {
    BilevelOptions o;
    o.outer = outer;
    reports.push_back(BilevelSolver(p, o).Solve());
  }
  return reports;
}

TEST(Nlopt, EveryVariantReachesThePddpOptimum) {
  for (const Problem& p : {LqrWithPreferredMass(), PendulumWithPreferredLength()}) {
    const SolveReport pddp = PddpSolver(p).Solve();
    ASSERT_EQ(pddp.status, SolveStatus::kConverged) << pddp.reason;
    std::printf("%s: PDDP J = %.12f theta = %.10f (%d it)\n", p.name().c_str(), pddp.cost, pddp.theta[0],
                pddp.iterations);
    for (const SolveReport& r : AllNloptVariants(p)) {
      std::printf("  %-16s %-14s J = %.12f theta = %.10f (%d evaluations, %d outer)\n", r.solver.c_str(),
                  SolveStatusName(r.status).c_str(), r.cost, r.theta[0], r.function_evaluations, r.outer_iterations);
      EXPECT_EQ(r.status, SolveStatus::kConverged) << p.name() << " " << r.solver << ": " << r.reason;
      EXPECT_NEAR(r.cost, pddp.cost, 1e-6 * std::abs(pddp.cost)) << p.name() << " " << r.solver;
      EXPECT_NEAR(r.theta[0], pddp.theta[0], 1e-5) << p.name() << " " << r.solver;
      EXPECT_LE(r.max_bound_violation, 0.0) << r.solver;
    }
  }
}

// dJ*/dθ by the envelope theorem against central differences of J*(θ) (each a tight inner solve).
TEST(Nlopt, BilevelEnvelopeGradientMatchesFiniteDifferencesOfTheInnerOptimum) {
  for (const Problem& p : {LqrWithPreferredMass(), PendulumWithPreferredLength()}) {
    BilevelOptions o;
    o.inner.gradient_tolerance = 1e-12;
    const BilevelSolver bilevel(p, o);
    const Vector theta = p.nominal_theta();
    Matrix U = p.initial_controls();
    Vector gradient;
    std::string reason;
    const double J = bilevel.OptimalCost(theta, U, &gradient, &reason);
    ASSERT_TRUE(std::isfinite(J)) << reason;
    const double h = 1e-5 * std::abs(theta[0]);
    Matrix U_plus = U, U_minus = U;
    const double J_plus = bilevel.OptimalCost(theta + Vector::Constant(1, h), U_plus, nullptr, &reason);
    const double J_minus = bilevel.OptimalCost(theta - Vector::Constant(1, h), U_minus, nullptr, &reason);
    const double fd = (J_plus - J_minus) / (2.0 * h);
    std::printf("%s: dJ*/dtheta envelope %.10f, central difference %.10f\n", p.name().c_str(), gradient[0], fd);
    EXPECT_GT(std::abs(gradient[0]), 1e-3);  // not a trivially zero gradient
    EXPECT_NEAR(gradient[0], fd, 1e-6 * std::max(1.0, std::abs(fd)));
  }
}

TEST(Nlopt, BilevelAndReducedSlsqpRecoverCartpoleParameters) {
  const Vector theta_true = (Vector(3) << 1.0, 0.1, 0.5).finished();
  const Problem p = testing_fixtures::CartpoleEstimation(theta_true, (Vector(3) << 1.3, 0.15, 0.4).finished());
  const SolveReport bilevel = BilevelSolver(p).Solve();
  const SolveReport slsqp = NloptReducedSolver(p).Solve();
  for (const SolveReport& r : {bilevel, slsqp}) {
    std::printf("%s: %s, theta = %s (%d evaluations)\n", r.solver.c_str(), SolveStatusName(r.status).c_str(),
                (std::to_string(r.theta[0]) + " " + std::to_string(r.theta[1]) + " " + std::to_string(r.theta[2])).c_str(),
                r.function_evaluations);
    EXPECT_EQ(r.status, SolveStatus::kConverged) << r.solver << ": " << r.reason;
    EXPECT_LT(((r.theta - theta_true).array() / theta_true.array()).abs().maxCoeff(), 1e-5) << r.solver;
  }
}

TEST(Nlopt, AToleranceStopAtAKktPointIsJudgedByTheTranscriptionsKktError) {
  // L-BFGS on the LQR task with θ free stops on ftol at J* (to 5e-9), its projected gradient
  // 5.5e-7 above the 1e-7 test: that had been a numerical failure at a correct answer.
  const Problem p = tasks::FindTask("lqr").make({});
  NloptReducedOptions o;
  o.algorithm = NloptReducedOptions::Algorithm::kLbfgs;
  const SolveReport r = NloptReducedSolver(p, o).Solve();
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
  EXPECT_NE(r.reason.find("the transcription's KKT error"), std::string::npos) << r.reason;
  const SolveReport pddp = PddpSolver(p).Solve();
  ASSERT_EQ(pddp.status, SolveStatus::kConverged) << pddp.reason;
  EXPECT_NEAR(r.cost, pddp.cost, 1e-7 * pddp.cost);
  o.kkt_certification_tolerance = 0.0;
  EXPECT_EQ(NloptReducedSolver(p, o).Solve().status, SolveStatus::kNumericalFailure);
  // A loose ftol stops far from the optimum: still a failure, and it says how far.
  o.kkt_certification_tolerance = 1e-6;
  o.relative_cost_tolerance = 1e-2;
  const SolveReport early = NloptReducedSolver(p, o).Solve();
  EXPECT_EQ(early.status, SolveStatus::kNumericalFailure) << early.reason;
  EXPECT_NE(early.reason.find("the transcription's KKT error"), std::string::npos) << early.reason;
  o.kkt_certification_tolerance = -1.0;
  EXPECT_EQ(NloptReducedSolver(p, o).Solve().status, SolveStatus::kInvalidOptions);
  // NLopt's generic failure (L-BFGS's line search) at a KKT point: the pendulum window's
  // estimate, KKT error 1.1e-7, the gradient test at 3.5e-7 against 1e-7.
  NloptReducedOptions lbfgs;
  lbfgs.algorithm = NloptReducedOptions::Algorithm::kLbfgs;
  const SolveReport window = NloptReducedSolver(tasks::FindTask("pendulum_window").make({}), lbfgs).Solve();
  EXPECT_EQ(window.status, SolveStatus::kConverged) << window.reason;
  EXPECT_NE(window.reason.find("NLopt: failure"), std::string::npos) << window.reason;
}

TEST(Nlopt, FailuresBecomeStatusesNotExceptions) {
  const Problem p = LqrWithPreferredMass();
  // An inner DDP that cannot converge (the pendulum needs more than one iteration; LQR does not)
  // stops the outer loop through NLopt's forced stop.
  BilevelOptions starved;
  starved.inner.max_iterations = 1;
  const SolveReport forced = BilevelSolver(PendulumWithPreferredLength(), starved).Solve();
  EXPECT_EQ(forced.status, SolveStatus::kNumericalFailure);
  EXPECT_NE(forced.reason.find("inner"), std::string::npos) << forced.reason;
  // Too few evaluations: max iterations, with NLopt's reason.
  NloptReducedOptions short_run;
  short_run.max_evaluations = 3;
  const SolveReport capped = NloptReducedSolver(p, short_run).Solve();
  EXPECT_EQ(capped.status, SolveStatus::kMaxIterations);
  EXPECT_NE(capped.reason.find("MAXEVAL"), std::string::npos) << capped.reason;
  // Invalid options and problems the baselines cannot take.
  NloptReducedOptions bad;
  bad.max_evaluations = 0;
  EXPECT_EQ(NloptReducedSolver(p, bad).Solve().status, SolveStatus::kInvalidOptions);
  EXPECT_EQ(NloptReducedSolver(tasks::MakeSteering()).Solve().status, SolveStatus::kInvalidProblem);
  EXPECT_EQ(BilevelSolver(tasks::MakeSteering()).Solve().status, SolveStatus::kInvalidProblem);
  EXPECT_EQ(NloptReducedSolver(p).Solve(Matrix::Constant(1, 30, NAN), p.nominal_theta()).status,
            SolveStatus::kInvalidProblem);
}

}  // namespace
}  // namespace ocp
