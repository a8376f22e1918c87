// Terminal inequalities h(x_T; θ) ≤ 0 in every form that takes them: the transcription solvers
// (Ipopt, the SQP) through slacked rows, the shooting solvers through the -al loop's PHR terms.
// Checked against the analytic optimum of fixtures::TerminalInequalityProblem, against each
// other, and where the inequality is inactive against the problem without it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "path_constraint_fixtures.h"
#include "solver_registry.h"

namespace ocp {
namespace {

TEST(TerminalInequality, EverySolverReachesTheAnalyticOptimumWithBothRowsActive) {
  const Problem p = fixtures::TerminalInequalityProblem(50);
  SolveReport reference;
  for (const std::string solver : {"ipopt", "sqp", "pddp-al", "pddp-gn-al"}) {
    const SolveReport r = RunSolver(solver, p);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << solver << ": " << r.reason;
    EXPECT_LT(r.max_bound_violation, 1e-7) << solver;
    const Vector xT = r.states.col(p.horizon());
    EXPECT_NEAR(xT[0], 1.0, 1e-6) << solver << ": reaches exactly θ² = 1";
    EXPECT_NEAR(xT[1], 1.0, 1e-6) << solver << ": arrives at the speed limit";
    EXPECT_NEAR(r.theta[0], 1.0, 1e-6) << solver << ": θ on its lower bound";
    // Piecewise-constant thrust on 50 stages: within 1e-3 of the continuous optimum (an O(h²) gap).
    EXPECT_NEAR(r.cost, fixtures::kTerminalInequalityOptimum, 1e-3) << solver;
    if (solver == "ipopt") reference = r;
    else EXPECT_NEAR(r.cost, reference.cost, 1e-7 * reference.cost) << solver;
  }
}

// Loosened to h = (θ² − 5 − x_T, v_T² − 25): inactive at the optimum, which is then that of the
// problem without them (θ = 3/2, u = 0, J = 0).
struct FarLimits {
  static constexpr int kNc = 2, kNx = 2, kNp = 1;
  template <class T>
  void operator()(const T* x, const T* p, T* h) const {
    h[0] = p[0] * p[0] - 5.0 - x[0];
    h[1] = x[1] * x[1] - 25.0;
  }
};

TEST(TerminalInequality, AnInactiveInequalityLeavesTheOptimumAlone) {
  ProblemDefinition def = fixtures::TerminalInequalityProblem(20).definition();
  def.terminal_inequality = MakeAutoDiffTerminalConstraint(FarLimits{});
  def.initial_controls = Matrix::Constant(1, 20, 0.5);
  const Problem p(std::move(def));
  for (const std::string solver : {"ipopt", "sqp", "pddp-al"}) {
    const SolveReport r = RunSolver(solver, p);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << solver << ": " << r.reason;
    EXPECT_NEAR(r.cost, 0.0, 1e-8) << solver;
    EXPECT_NEAR(r.theta[0], 1.5, 1e-4) << solver;
  }
}

TEST(TerminalInequality, PlainShootingSolversRefuseItByName) {
  const Problem p = fixtures::TerminalInequalityProblem(10);
  EXPECT_EQ(p.ConstraintsBeyondBoxes(), "terminal inequalities");
  for (const std::string solver : {"pddp", "ilqr", "pddp-ms"}) {
    const SolveReport r = RunSolver(solver, p);
    EXPECT_EQ(r.status, SolveStatus::kInvalidProblem) << solver;
    EXPECT_NE(r.reason.find("terminal inequalities"), std::string::npos) << solver << ": " << r.reason;
  }
}

TEST(TerminalInequality, AWrongSizedModelIsNamed) {
  ProblemDefinition def = fixtures::TerminalInequalityProblem(10).definition();
  def.terminal_inequality = MakeAutoDiffPathConstraint(fixtures::SpeedLimit{});  // takes a control
  try {
    Problem p(std::move(def));
    FAIL() << "accepted a terminal inequality with a control";
  } catch (const InvalidProblemError& e) {
    EXPECT_NE(std::string(e.what()).find("terminal_inequality.nu"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ocp
