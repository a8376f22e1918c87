// Integrated running costs (running_cost.h): the quadrature is the integrator's own rule applied to
// a cost state, it converges at the integrator's order where a point-evaluated cost is first order,
// and the tasks that carried their cost as a state keep their values without it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "ocp/autodiff.h"
#include "ocp/derivative_check.h"
#include "ocp/running_cost.h"
#include "ocp/shooting_form.h"
#include "problems/pendulum.h"
#include "problems/switched_lq.h"

namespace ocp {
namespace {

using tasks::PendulumDynamics;

// ℓ = x1² + 0.1 x2² + m u²: depends on the state (so the rule matters) and on θ.
struct PendulumEffort {
  static constexpr int kNx = 2, kNu = 1, kNp = 3;
  template <class T>
  T operator()(const T* x, const T* u, const T* p) const {
    return x[0] * x[0] + 0.1 * x[1] * x[1] + p[0] * u[0] * u[0];
  }
};

// The pendulum with the cost as a third state q̇ = ℓ: the formulation the quadrature replaces.
struct PendulumWithCostState {
  static constexpr int kNx = 3, kNu = 1, kNp = 3;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    PendulumDynamics{}(x, u, p, xdot);
    xdot[2] = PendulumEffort{}(x, u, p);
  }
};

const Vector kTheta = (Vector(3) << 1.2, 0.8, 0.05).finished();

TEST(RunningCost, IsTheIntegratorsRuleAppliedToACostState) {
  const double x[3] = {0.7, -1.3, 0.0}, u[1] = {0.4};
  for (Integrator integrator : {Integrator::kExplicitEuler, Integrator::kRK4}) {
    for (double dt : {0.3, 0.05}) {
      double augmented_next[3];
      IntegrateStep(PendulumWithCostState{}, integrator, dt, x, u, kTheta.data(), augmented_next);
      const double integrated =
          IntegrateRunningCost(PendulumDynamics{}, PendulumEffort{}, integrator, dt, x, u, kTheta.data());
      EXPECT_NEAR(integrated, augmented_next[2], 1e-15 * std::abs(augmented_next[2]))
          << IntegratorName(integrator) << " dt " << dt;
    }
  }
}

// J = ∫_0^1 ℓ dt under u = 0.4 held, by T stages of `rule`: "integrated" (running_cost.h) or
// "point" (Δt ℓ(x_t, u_t), the rectangle rule), states by `integrator`.
double HorizonCost(int T, Integrator integrator, bool integrated) {
  const double dt = 1.0 / T;
  const auto dynamics = MakeDiscretizedDynamics(PendulumDynamics{}, integrator, dt);
  const auto cost = MakeIntegratedRunningCost(PendulumDynamics{}, PendulumEffort{}, integrator, dt);
  Vector x = (Vector(2) << 0.7, -1.3).finished(), next(2);
  const Vector u = Vector::Constant(1, 0.4);
  double J = 0.0;
  for (int t = 0; t < T; ++t) {
    J += integrated ? cost->Evaluate(x, u, kTheta) : dt * PendulumEffort{}(x.data(), u.data(), kTheta.data());
    dynamics->Evaluate(x, u, kTheta, next);
    x = next;
  }
  return J;
}

// log2 of successive error ratios against a reference at T = 5120, T = 20..160.
std::vector<double> ObservedOrders(Integrator integrator, bool integrated) {
  const double reference = HorizonCost(5120, Integrator::kRK4, true);
  std::vector<double> orders;
  double previous_error = 0.0;
  for (int T = 20; T <= 160; T *= 2) {
    const double error = std::abs(HorizonCost(T, integrator, integrated) - reference);
    if (T > 20) orders.push_back(std::log2(previous_error / error));
    previous_error = error;
  }
  return orders;
}

TEST(RunningCost, ConvergesAtTheIntegratorsOrderWhereAPointCostIsFirstOrder) {
  for (double order : ObservedOrders(Integrator::kRK4, true)) EXPECT_NEAR(order, 4.0, 0.3);
  for (double order : ObservedOrders(Integrator::kRK4, false)) EXPECT_NEAR(order, 1.0, 0.15);
  for (double order : ObservedOrders(Integrator::kExplicitEuler, true)) EXPECT_NEAR(order, 1.0, 0.15);
  // The point of it: at T = 40, fourth order is worth several digits over the rectangle rule.
  const double reference = HorizonCost(5120, Integrator::kRK4, true);
  EXPECT_LT(std::abs(HorizonCost(40, Integrator::kRK4, true) - reference),
            1e-3 * std::abs(HorizonCost(40, Integrator::kRK4, false) - reference));
}

TEST(RunningCost, DerivativesMatchFiniteDifferences) {
  const Vector x = (Vector(2) << 0.7, -1.3).finished(), u = Vector::Constant(1, 0.4);
  for (Integrator integrator : {Integrator::kExplicitEuler, Integrator::kRK4}) {
    const auto cost = MakeIntegratedRunningCost(PendulumDynamics{}, PendulumEffort{}, integrator, 0.1);
    const DerivativeCheckResult check = CheckCostDerivatives(*cost, x, u, kTheta, ParameterScaledSteps(3, kTheta));
    EXPECT_LT(check.first_order_error, 1e-7) << check.Summary();
    EXPECT_LT(check.second_order_error, 1e-6) << check.Summary();
  }
}

// With several integrator steps per stage the cost is still the rule applied to a cost state,
// integrated in as many steps; the state is the dynamics' (Discretized with the same steps).
TEST(RunningCost, StepsPerStageIntegrateTheCostStateInAsManySteps) {
  const double x[3] = {0.7, -1.3, 0.0}, u[1] = {0.4};
  for (Integrator integrator : {Integrator::kExplicitEuler, Integrator::kRK4}) {
    double augmented_next[3], next[2];
    IntegrateSteps(PendulumWithCostState{}, integrator, 0.3, 4, x, u, kTheta.data(), augmented_next);
    Discretized<PendulumDynamics>(PendulumDynamics{}, integrator, 0.3, 4)(x, u, kTheta.data(), next);
    const double integrated =
        IntegrateRunningCostSteps(PendulumDynamics{}, PendulumEffort{}, integrator, 0.3, 4, x, u, kTheta.data());
    EXPECT_NEAR(integrated, augmented_next[2], 1e-14 * std::abs(augmented_next[2])) << IntegratorName(integrator);
    EXPECT_NEAR(next[0], augmented_next[0], 1e-15);
    EXPECT_NEAR(next[1], augmented_next[1], 1e-15);
    const auto cost = MakeIntegratedRunningCost(PendulumDynamics{}, PendulumEffort{}, integrator, 0.3, 4);
    const Vector xv = (Vector(2) << 0.7, -1.3).finished(), uv = Vector::Constant(1, 0.4);
    EXPECT_NEAR(cost->Evaluate(xv, uv, kTheta), integrated, 1e-15 * std::abs(integrated));
    const DerivativeCheckResult check = CheckCostDerivatives(*cost, xv, uv, kTheta, ParameterScaledSteps(3, kTheta));
    EXPECT_LT(check.first_order_error, 1e-7) << check.Summary();
    EXPECT_LT(check.second_order_error, 1e-6) << check.Summary();
  }
  EXPECT_THROW(MakeIntegratedRunningCost(PendulumDynamics{}, PendulumEffort{}, Integrator::kRK4, 0.1, 0),
               InvalidProblemError);
}

TEST(RunningCost, RejectsABadStepOrIntegratorByName) {
  try {
    MakeIntegratedRunningCost(PendulumDynamics{}, PendulumEffort{}, Integrator::kRK4, 0.0);
    FAIL() << "a zero step was accepted";
  } catch (const InvalidProblemError& e) {
    EXPECT_NE(std::string(e.what()).find("time_step"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakeIntegratedRunningCost(PendulumDynamics{}, PendulumEffort{}, static_cast<Integrator>(7), 0.1),
               InvalidProblemError);
}

// switched_lq's earlier formulation: the running cost as a third state, Φ = q(2) + terminal terms.
struct SwitchedLqModeWithCostState {
  static constexpr int kNx = 3, kNu = 1, kNp = 1;
  tasks::SwitchedLqMode mode;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    mode(x, u, p, xdot);
    xdot[2] = tasks::SwitchedLqRunning{mode}(x, u, p);
  }
};

TEST(RunningCost, SwitchedLqKeepsTheValueOfItsCostState) {
  const int T = 40, per_mode = T / 2;
  const Problem problem = tasks::MakeSwitchedLq({T});
  ASSERT_EQ(problem.nx(), 2);
  const tasks::SwitchedLqMode modes[2] = {{0.6, 1.2, -0.8, 3.4, 1.0, 1.0, true}, {4.0, 3.0, -1.0, 0.0, 2.0, -1.0, false}};
  const Vector theta = Vector::Constant(1, 0.7);
  Matrix U(1, T);
  for (int t = 0; t < T; ++t) U(0, t) = std::sin(0.3 * t);
  const ShootingForm shooting(problem);
  Matrix X;
  ASSERT_TRUE(shooting.Rollout(U, theta, X));
  const double J = shooting.Cost(X, U, theta);

  double x[3] = {0.0, 2.0, 0.0}, next[3];
  for (int t = 0; t < T; ++t) {
    const SwitchedLqModeWithCostState f{modes[t < per_mode ? 0 : 1]};
    IntegrateStep(f, Integrator::kRK4, 1.0 / per_mode, x, U.col(t).data(), theta.data(), next);
    std::copy(next, next + 3, x);
  }
  const double e1 = x[0] - 4.0, e2 = x[1] - 2.0;
  EXPECT_NEAR(J, x[2] + 0.5 * (e1 * e1 + e2 * e2), 1e-12 * std::abs(J));
}

}  // namespace
}  // namespace ocp
