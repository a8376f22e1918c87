// Free final time (free_final_time.h): the stages integrate in physical time scaled by θ_0 = t_f,
// the running cost is integrated over physical time (∫1 dt = t_f exactly), terminal models move
// onto θ = (t_f, φ), and the derivatives with respect to t_f match finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ocp/derivative_check.h"
#include "ocp/free_final_time.h"
#include "ocp/shooting_form.h"

namespace ocp {
namespace {

// ẋ = φ x + u (φ a model parameter), ℓ = 1 + x² u².
struct Growth {
  static constexpr int kNx = 1, kNu = 1, kNp = 1;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    xdot[0] = p[0] * x[0] + u[0];
  }
};
struct Clock {
  static constexpr int kNx = 1, kNu = 1, kNp = 1;
  template <class T>
  T operator()(const T*, const T*, const T*) const {
    return T(1.0);
  }
};
struct Mixed {
  static constexpr int kNx = 1, kNu = 1, kNp = 1;
  template <class T>
  T operator()(const T* x, const T* u, const T*) const {
    return 1.0 + x[0] * x[0] * u[0] * u[0];
  }
};

TEST(FreeFinalTime, TheRunningCostIsIntegratedOverPhysicalTime) {
  for (Integrator integrator : {Integrator::kExplicitEuler, Integrator::kRK4}) {
    const auto stages = FreeFinalTimeStages(Growth{}, Clock{}, integrator, 7);
    ASSERT_EQ(stages.size(), 7u);
    const Vector theta = (Vector(2) << 2.5, -0.3).finished();  // t_f = 2.5 s, φ = −0.3
    Vector x = Vector::Constant(1, 1.0), next(1);
    const Vector u = Vector::Constant(1, 0.2);
    double elapsed = 0.0;
    for (const Stage& stage : stages) {
      elapsed += stage.cost->Evaluate(x, u, theta);
      stage.dynamics->Evaluate(x, u, theta, next);
      x = next;
    }
    EXPECT_NEAR(elapsed, 2.5, 1e-14) << IntegratorName(integrator);
    // The state followed ẋ = φ x + u over 2.5 s: x(t) = (1 + u/φ) e^{φt} − u/φ (RK4: to O(h⁴)).
    const double exact = (1.0 + 0.2 / -0.3) * std::exp(-0.3 * 2.5) - 0.2 / -0.3;
    EXPECT_NEAR(x[0], exact, integrator == Integrator::kRK4 ? 1e-5 : 5e-2) << IntegratorName(integrator);
  }
}

TEST(FreeFinalTime, DerivativesWithRespectToTheFinalTimeMatchFiniteDifferences) {
  const auto stages = FreeFinalTimeStages(Growth{}, Mixed{}, Integrator::kRK4, 10);
  const Vector x = Vector::Constant(1, 0.8), u = Vector::Constant(1, -0.4);
  const Vector theta = (Vector(2) << 1.7, 0.6).finished();
  const auto steps = ParameterScaledSteps(2, theta);
  const DerivativeCheckResult dynamics =
      CheckDynamicsDerivatives(*stages[0].dynamics, x, u, theta, Vector::Constant(1, 0.9), steps);
  EXPECT_LT(dynamics.first_order_error, 1e-7) << dynamics.Summary();
  EXPECT_LT(dynamics.second_order_error, 1e-5) << dynamics.Summary();
  const DerivativeCheckResult cost = CheckCostDerivatives(*stages[0].cost, x, u, theta, steps);
  EXPECT_LT(cost.first_order_error, 1e-7) << cost.Summary();
  EXPECT_LT(cost.second_order_error, 1e-5) << cost.Summary();
}

struct Target {  // c = x − φ: a terminal model on (x; φ)
  static constexpr int kNc = 1, kNx = 1, kNp = 1;
  template <class T>
  void operator()(const T* x, const T* p, T* c) const {
    c[0] = x[0] - p[0];
  }
};
struct Miss {
  static constexpr int kNx = 1, kNp = 1;
  template <class T>
  T operator()(const T* x, const T* p) const {
    return (x[0] - p[0]) * (x[0] - p[0]);
  }
};

TEST(FreeFinalTime, TerminalModelsReadTheirParametersAfterTheFinalTime) {
  const Vector x = Vector::Constant(1, 2.0), theta = (Vector(2) << 9.0, 0.5).finished();
  const auto c = MakeAutoDiffTerminalConstraint(TerminalConstraintOnPhysicalParameters<Target>{{}});
  ASSERT_EQ(c->np(), 2);
  Vector value(1);
  c->Evaluate(x, Vector(), theta, value);
  EXPECT_EQ(value[0], 1.5);
  const auto phi = MakeAutoDiffTerminalCost(TerminalCostOnPhysicalParameters<Miss>{{}});
  EXPECT_EQ(phi->Evaluate(x, Vector(), theta), 2.25);
  const auto time = MakeAutoDiffTerminalCost(FinalTimeCost<1, 2>{});
  EXPECT_EQ(time->Evaluate(x, Vector(), theta), 9.0);
  EXPECT_TRUE(time->HasConstantHessian());
}

TEST(FreeFinalTime, PhysicalTimesAndBadHorizons) {
  const Vector t = PhysicalTimes(2.0, 4);
  ASSERT_EQ(t.size(), 5);
  EXPECT_EQ(t[0], 0.0);
  EXPECT_EQ(t[2], 1.0);
  EXPECT_EQ(t[4], 2.0);
  try {
    FreeFinalTimeStages(Growth{}, Integrator::kRK4, 0);
    FAIL() << "T = 0 accepted";
  } catch (const InvalidProblemError& e) {
    EXPECT_NE(std::string(e.what()).find("horizon"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ocp
