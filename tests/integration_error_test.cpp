// The integration-error check (ocp/integration_error.h): it reads the local error of each step
// against a finer integration (checked in closed form on a linear model), is not computed for
// models that are not discretised continuous ones or for bad input, and tells an answer that
// lives on the integrator's error from a resolved one (the pendulum with θ free).
#include "ocp/integration_error.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ddp/pddp_solver.h"
#include "ocp/autodiff.h"
#include "ocp/time_varying.h"
#include "problems/pendulum.h"

namespace ocp {
namespace {

// ẋ = a x (a = p[0]) + u: one RK4 step multiplies x by P4(a h) = 1 + z + z²/2 + z³/6 + z⁴/24.
struct Linear {
  static constexpr int kNx = 1, kNu = 1, kNp = 1;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    xdot[0] = p[0] * x[0] + u[0];
  }
};
// The same as a discrete map: no continuous model behind it.
struct LinearMap {
  static constexpr int kNx = 1, kNu = 1, kNp = 1;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* x_next) const {
    x_next[0] = x[0] + 0.1 * (p[0] * x[0] + u[0]);
  }
};

struct Effort {
  static constexpr int kNx = 1, kNu = 1, kNp = 1;
  template <class T>
  T operator()(const T*, const T* u, const T*) const {
    return 0.5 * u[0] * u[0];
  }
};
struct Arrival {
  static constexpr int kNx = 1, kNp = 1;
  template <class T>
  T operator()(const T* x, const T*) const {
    return 0.5 * x[0] * x[0];
  }
};
// ẋ = t⁵ (x, u, θ unused).
struct FifthPower {
  static constexpr int kNx = 1, kNu = 1, kNp = 1;
  template <class T>
  void operator()(double t, const T*, const T*, const T*, T* xdot) const {
    xdot[0] = T(t * t * t * t * t);
  }
};

Problem LinearProblem(std::shared_ptr<const DynamicsModel> dynamics, int horizon) {
  ProblemDefinition def;
  def.name = "linear";
  def.stages.assign(horizon, Stage{std::move(dynamics), MakeAutoDiffStageCost(Effort{})});
  def.terminal_cost = MakeAutoDiffTerminalCost(Arrival{});
  def.x0 = Vector::Ones(1);
  def.theta = Vector::Constant(1, -5.0);
  return Problem(def);
}

double P4(double z) { return 1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0; }

TEST(IntegrationError, IsTheLocalErrorOfEachStepAgainstAFinerIntegration) {
  const double a = -5.0, h = 0.2;  // z = a h = -1: RK4's one-step error is 1.4e-3 of x
  const Problem p = LinearProblem(MakeDiscretizedDynamics(Linear{}, Integrator::kRK4, h), 3);
  Matrix X(1, 4);
  X << 0.5, 4.0, -2.0, 0.0;  // any states: the check compares the map with itself at each x_t
  const Matrix U = Matrix::Zero(1, 3);
  const Vector theta = Vector::Constant(1, a);
  const IntegrationError e = ComputeIntegrationError(p, X, U, theta);
  ASSERT_TRUE(e.computed) << e.reason;
  // 16 steps of h/16 against one: |P4(z/16)^16 − P4(z)| |x_t|, relative to max_t |x_t| = 4.
  const double expected = std::abs(std::pow(P4(a * h / 16.0), 16) - P4(a * h)) * 4.0 / 4.0;
  EXPECT_NEAR(e.error, expected, 1e-12);
  EXPECT_GT(e.error, 1e-3);
  EXPECT_EQ(e.stage, 1);  // where |x_t| is largest
  EXPECT_EQ(e.state, 0);
  // The refined map converges to the exact flow: the check nearly equals the true local error.
  EXPECT_NEAR(e.error, std::abs(std::exp(a * h) - P4(a * h)), 1e-5);
}

TEST(IntegrationError, TimeVaryingStagesAreRefinedOnTheirOwnInterval) {
  // RK4 on ẋ = t⁵ over [1, 1.5] is Simpson's rule, exact to degree 3: its error (1.6e-3) shows,
  // and 16 steps on the same interval come within 3e-8 of the exact integral.
  const Problem p = LinearProblem(
      MakeAutoDiffDynamics(TimeVaryingDiscretized<FifthPower>{FifthPower{}, Integrator::kRK4, 1.0, 0.5}), 1);
  const Matrix X = Matrix::Zero(1, 2), U = Matrix::Zero(1, 1);
  const Vector theta = Vector::Zero(1);
  const IntegrationError e = ComputeIntegrationError(p, X, U, theta);
  ASSERT_TRUE(e.computed) << e.reason;
  const double exact = (std::pow(1.5, 6) - 1.0) / 6.0;
  Vector one(1);
  p.dynamics(0).Evaluate(X.col(0), U.col(0), theta, one);
  EXPECT_GT(std::abs(one[0] - exact), 1e-3);
  EXPECT_NEAR(e.error, std::abs(one[0] - exact), 1e-7);
}

TEST(IntegrationError, IsNotComputedForDiscreteMapsOrBadInput) {
  const Problem discrete = LinearProblem(MakeAutoDiffDynamics(LinearMap{}), 2);
  const Matrix X = Matrix::Ones(1, 3), U = Matrix::Zero(1, 2);
  const Vector theta = Vector::Constant(1, -1.0);
  IntegrationError e = ComputeIntegrationError(discrete, X, U, theta);
  EXPECT_FALSE(e.computed);
  EXPECT_TRUE(std::isnan(e.error));
  EXPECT_NE(e.reason.find("stage 0"), std::string::npos) << e.reason;

  const Problem p = LinearProblem(MakeDiscretizedDynamics(Linear{}, Integrator::kRK4, 0.1), 2);
  e = ComputeIntegrationError(p, Matrix::Ones(1, 2), U, theta);  // one state column short
  EXPECT_FALSE(e.computed);
  EXPECT_NE(e.reason.find("sizes"), std::string::npos) << e.reason;
  Matrix bad = X;
  bad(0, 1) = NAN;
  e = ComputeIntegrationError(p, bad, U, theta);
  EXPECT_FALSE(e.computed);
  EXPECT_NE(e.reason.find("not finite"), std::string::npos) << e.reason;
  e = ComputeIntegrationError(p, X, U, theta, 1);
  EXPECT_FALSE(e.computed);
  EXPECT_NE(e.reason.find("refinement"), std::string::npos) << e.reason;
}

// The pendulum with θ free drives mass and length to their lower bounds and puts the damping
// pole b/(m l²) at RK4's stability limit (z = −2.7 on 0.05 s steps): the "optimum" of the
// discrete problem that every solver agrees on is not one of the pendulum. With θ held the
// swing-up is resolved.
TEST(IntegrationError, TellsThePendulumCoDesignArtefactFromTheResolvedSwingUp) {
  const Problem p = tasks::MakePendulum();
  const SolveReport pddp = PddpSolver(p).Solve();
  ASSERT_EQ(pddp.status, SolveStatus::kConverged) << pddp.reason;
  const IntegrationError free = ComputeIntegrationError(p, pddp.states, pddp.controls, pddp.theta);
  ASSERT_TRUE(free.computed) << free.reason;
  EXPECT_GT(free.error, 1.0);
  const double b = pddp.theta[2], m = pddp.theta[0], l = pddp.theta[1];
  EXPECT_GT(b / (m * l * l) * p.time_step(), 2.0);  // the damping pole near RK4's limit, 2.785

  PddpOptions fixed;
  fixed.optimize_parameters = false;
  const SolveReport ddp = PddpSolver(p, fixed).Solve();
  ASSERT_EQ(ddp.status, SolveStatus::kConverged) << ddp.reason;
  const IntegrationError held = ComputeIntegrationError(p, ddp.states, ddp.controls, ddp.theta);
  ASSERT_TRUE(held.computed) << held.reason;
  EXPECT_LT(held.error, 1e-5);
}

}  // namespace
}  // namespace ocp
