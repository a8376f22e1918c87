// The discrete maps are exactly the integrators' definitions, and the linear task is exactly A x + B u.
#include <gtest/gtest.h>

#include <cmath>

#include "ocp/autodiff.h"
#include "problems/lqr.h"
#include "problems/pendulum.h"

namespace ocp {
namespace {

using tasks::PendulumDynamics;

Vector Xdot(const PendulumDynamics& f, const Vector& x, const Vector& u, const Vector& p) {
  Vector xdot(2);
  f(x.data(), u.data(), p.data(), xdot.data());
  return xdot;
}

class IntegratorTest : public ::testing::Test {
 protected:
  PendulumDynamics f;
  Vector x = (Vector(2) << 0.7, -1.3).finished();
  Vector u = Vector::Constant(1, 0.4);
  Vector p = (Vector(3) << 1.2, 0.8, 0.05).finished();
  double dt = 0.05;
};

TEST_F(IntegratorTest, EulerIsOneExplicitStep) {
  const AutoDiffDynamics<Discretized<PendulumDynamics>> map({f, Integrator::kExplicitEuler, dt});
  Vector next(2);
  map.Evaluate(x, u, p, next);
  const Vector expected = x + dt * Xdot(f, x, u, p);
  EXPECT_LT((next - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST_F(IntegratorTest, Rk4IsTheClassicalFourStageRule) {
  const AutoDiffDynamics<Discretized<PendulumDynamics>> map({f, Integrator::kRK4, dt});
  Vector next(2);
  map.Evaluate(x, u, p, next);
  const Vector k1 = Xdot(f, x, u, p);
  const Vector k2 = Xdot(f, x + 0.5 * dt * k1, u, p);
  const Vector k3 = Xdot(f, x + 0.5 * dt * k2, u, p);
  const Vector k4 = Xdot(f, x + dt * k3, u, p);
  const Vector expected = x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  EXPECT_LT((next - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST_F(IntegratorTest, Rk4IsFourthOrderAndEulerFirstOrder) {
  // Global error over a fixed interval against a very fine RK4 reference: halving the step
  // divides the error by about 2^4 for RK4 and 2 for Euler.
  const double t_end = 1.0;
  auto integrate = [&](Integrator rule, int steps) {
    const AutoDiffDynamics<Discretized<PendulumDynamics>> map({f, rule, t_end / steps});
    Vector state = x, next(2);
    for (int k = 0; k < steps; ++k) {
      map.Evaluate(state, u, p, next);
      state = next;
    }
    return state;
  };
  const Vector reference = integrate(Integrator::kRK4, 4096);
  const double rk4_ratio = (integrate(Integrator::kRK4, 20) - reference).norm() /
                           (integrate(Integrator::kRK4, 40) - reference).norm();
  const double euler_ratio = (integrate(Integrator::kExplicitEuler, 200) - reference).norm() /
                             (integrate(Integrator::kExplicitEuler, 400) - reference).norm();
  EXPECT_NEAR(rk4_ratio, 16.0, 2.0);
  EXPECT_NEAR(euler_ratio, 2.0, 0.2);
}

// A stage of `steps` steps is those steps chained: the value, and (the chain rule through the
// automatic derivatives) the Jacobian as the product of the shorter steps' Jacobians.
TEST_F(IntegratorTest, StepsPerStageAreThatManyShorterStepsChained) {
  for (Integrator rule : {Integrator::kExplicitEuler, Integrator::kRK4}) {
    const AutoDiffDynamics<Discretized<PendulumDynamics>> stage({f, rule, dt, 3});
    const AutoDiffDynamics<Discretized<PendulumDynamics>> step({f, rule, dt / 3});
    Vector next(2), state = x;
    Matrix stage_jacobian(2, 6), step_jacobian(2, 6);
    stage.Jacobian(x, u, p, next, stage_jacobian);
    // d x_k / d(x_0, u, θ), carried along the three steps.
    Matrix chained = Matrix::Zero(2, 6);
    chained.leftCols(2).setIdentity();
    for (int k = 0; k < 3; ++k) {
      Vector stepped(2);
      step.Jacobian(state, u, p, stepped, step_jacobian);
      Matrix carried = step_jacobian.leftCols(2) * chained;
      carried.rightCols(4) += step_jacobian.rightCols(4);
      chained = carried;
      state = stepped;
    }
    EXPECT_LT((next - state).cwiseAbs().maxCoeff(), 1e-15) << IntegratorName(rule);
    EXPECT_LT((stage_jacobian - chained).cwiseAbs().maxCoeff(), 1e-14) << IntegratorName(rule);
  }
  // And it is more accurate than one step of the stage: RK4's error falls by about 3^4.
  const AutoDiffDynamics<Discretized<PendulumDynamics>> one({f, Integrator::kRK4, 0.1});
  const AutoDiffDynamics<Discretized<PendulumDynamics>> three({f, Integrator::kRK4, 0.1, 3});
  const AutoDiffDynamics<Discretized<PendulumDynamics>> fine({f, Integrator::kRK4, 0.1, 600});
  Vector a(2), b(2), reference(2);
  one.Evaluate(x, u, p, a);
  three.Evaluate(x, u, p, b);
  fine.Evaluate(x, u, p, reference);
  EXPECT_NEAR((a - reference).norm() / (b - reference).norm(), 81.0, 25.0);
}

TEST(IntegratorNames, RoundTripAndRejectUnknown) {
  for (Integrator i : {Integrator::kExplicitEuler, Integrator::kRK4}) EXPECT_EQ(ParseIntegrator(IntegratorName(i)), i);
  try {
    ParseIntegrator("rk45");
    FAIL() << "expected InvalidProblemError";
  } catch (const InvalidProblemError& e) {
    EXPECT_EQ(e.field(), "integrator");
    EXPECT_NE(std::string(e.what()).find("rk45"), std::string::npos);
  }
  EXPECT_THROW(ValidateIntegrator(static_cast<Integrator>(7)), InvalidProblemError);
  EXPECT_THROW((Discretized<PendulumDynamics>(PendulumDynamics{}, static_cast<Integrator>(7), 0.1)),
               InvalidProblemError);
  EXPECT_THROW((Discretized<PendulumDynamics>(PendulumDynamics{}, Integrator::kRK4, 0.0)), InvalidProblemError);
  EXPECT_THROW((Discretized<PendulumDynamics>(PendulumDynamics{}, Integrator::kRK4, NAN)), InvalidProblemError);
  try {
    Discretized<PendulumDynamics>(PendulumDynamics{}, Integrator::kRK4, 0.1, 0);
    FAIL() << "zero steps per stage were accepted";
  } catch (const InvalidProblemError& e) {
    EXPECT_EQ(e.field(), "integrator_steps");
  }
}

TEST(LqrTask, MapIsExactlyAxPlusBu) {
  const Problem problem = tasks::MakeLqr();
  const double dt = problem.time_step();
  ASSERT_GT(dt, 0.0);
  Matrix A = Matrix::Identity(4, 4);
  A.topRightCorner(2, 2) = dt * Matrix::Identity(2, 2);
  Matrix B(4, 2);
  B << 0.5 * dt * dt * Matrix::Identity(2, 2), dt * Matrix::Identity(2, 2);
  const double mass = problem.nominal_theta()[0];

  const Vector x = (Vector(4) << 0.3, -1.1, 2.0, 0.7).finished();
  const Vector u = (Vector(2) << -0.4, 1.5).finished();
  Vector next(4);
  problem.dynamics(0).Evaluate(x, u, problem.nominal_theta(), next);
  EXPECT_LT((next - (A * x + B * u / mass)).cwiseAbs().maxCoeff(), 1e-15);

  Matrix J(4, 7);
  problem.dynamics(0).Jacobian(x, u, problem.nominal_theta(), next, J);
  EXPECT_LT((J.leftCols(4) - A).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((J.middleCols(4, 2) - B / mass).cwiseAbs().maxCoeff(), 1e-15);
  // ∂F/∂m = -B u / m².
  EXPECT_LT((J.col(6) + B * u / (mass * mass)).cwiseAbs().maxCoeff(), 1e-15);
}

}  // namespace
}  // namespace ocp
