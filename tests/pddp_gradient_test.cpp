// The DDP family's stopping gradients (pddp::ReducedGradient): the gradient of J in the
// coordinates u_t = v_t + K̃_t δx_t + M̃_t δθ of the last backward pass's gains (checked against
// central differences of J along that policy's rollout, with controls on their bounds), which is
// the open-loop gradient, also computed, where the gains are zero. (At an optimum on an unstable rollout it is small where the
// open-loop gradient is not: pddp_test, StopsOnAnUnstableRolloutAreKktPoints.)
#include <gtest/gtest.h>

#include <random>

#include "ddp/pddp_workspace.h"
#include "ocp/shooting_form.h"
#include "problems/registry.h"

namespace ocp {
namespace {

// J along the policy u_t = ū_t + δv_t + K̃_t (x_t − x̄_t) + M̃_t (θ − θ̄), no clamping; K̃, M̃ are
// the gains without the rows of controls on a bound at ū.
double PolicyCost(const Problem& p, const pddp::Workspace& w, const Matrix& dV, const Vector& theta) {
  const int T = p.horizon(), nu = p.nu();
  Matrix X(p.nx(), T + 1), U(nu, T);
  p.InitialState(theta, X.col(0));
  const Vector dtheta = (theta - w.theta).head(w.npo);
  for (int t = 0; t < T; ++t) {
    Vector du = dV.col(t) + w.K[t] * (X.col(t) - w.X.col(t)) + w.M[t] * dtheta;
    for (int i = 0; i < nu; ++i) {
      const double u = w.U(i, t);
      if (u <= p.control_bounds(t).lower[i] || u >= p.control_bounds(t).upper[i]) {
        du[i] = dV(i, t);  // held: no feedback
      }
    }
    U.col(t) = w.U.col(t) + du;
    p.dynamics(t).Evaluate(X.col(t), U.col(t), theta, X.col(t + 1));
  }
  return ShootingForm(p).Cost(X, U, theta);
}

TEST(PddpReducedGradient, IsTheGradientAlongTheLastGainsPolicy) {
  // The cart-pole with θ free at T = 20: every block (K and M feedback, F_θ, ℓ_θ) enters; the
  // controls ×3 put some stages on their bounds, so the held rows are exercised too.
  const Problem p = tasks::FindTask("cartpole").make({20, Integrator::kRK4});
  ASSERT_GT(p.np(), 0);
  pddp::Workspace w(p, p.np(), /*second_order=*/false);
  w.theta = p.nominal_theta();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  w.U = Matrix::NullaryExpr(p.nu(), p.horizon(), [&] { return 3.0 * p.control_bounds(0).upper[0] * unit(rng); });
  int held = 0;
  for (int t = 0; t < p.horizon(); ++t) {
    w.U.col(t) = w.U.col(t).cwiseMax(p.control_bounds(t).lower).cwiseMin(p.control_bounds(t).upper);
    held += (w.U.col(t).array() == p.control_bounds(t).lower.array()).count() +
            (w.U.col(t).array() == p.control_bounds(t).upper.array()).count();
  }
  ASSERT_GT(held, 0);
  ASSERT_LT(held, p.horizon() * p.nu());
  ASSERT_TRUE(ShootingForm(p).Rollout(w.U, w.theta, w.X));
  pddp::EvaluateDerivatives(p, w);
  ASSERT_TRUE(pddp::BackwardPass(p, 0.1, w));
  double gain = 0.0;
  for (int t = 0; t < p.horizon(); ++t) gain = std::max({gain, w.K[t].cwiseAbs().maxCoeff(), w.M[t].cwiseAbs().maxCoeff()});
  ASSERT_GT(gain, 1e-3) << "the gains must be nonzero for the test to say anything";
  pddp::ReducedGradient(p, w);

  double worst = 0.0, scale = 1.0;
  const Matrix zero = Matrix::Zero(p.nu(), p.horizon());
  for (int t = 0; t < p.horizon(); ++t) {
    for (int i = 0; i < p.nu(); ++i) {
      const double h = 1e-6;
      Matrix plus = zero, minus = zero;
      plus(i, t) = h;
      minus(i, t) = -h;
      const double fd = (PolicyCost(p, w, plus, w.theta) - PolicyCost(p, w, minus, w.theta)) / (2 * h);
      worst = std::max(worst, std::abs(fd - w.policy_grad_U(i, t)));
      scale = std::max(scale, std::abs(fd));
    }
  }
  for (int j = 0; j < p.np(); ++j) {
    const double h = 1e-6 * std::abs(w.theta[j]);
    Vector plus = w.theta, minus = w.theta;
    plus[j] += h;
    minus[j] -= h;
    const double fd = (PolicyCost(p, w, zero, plus) - PolicyCost(p, w, zero, minus)) / (2 * h);
    worst = std::max(worst, std::abs(fd - w.policy_grad_theta[j]) * std::abs(w.theta[j]));  // d J / d log θ
    scale = std::max(scale, std::abs(fd * w.theta[j]));
  }
  EXPECT_LT(worst / scale, 1e-6) << "worst absolute error " << worst << ", scale " << scale;

  // The open-loop gradient is ShootingForm's; with zero gains the policy's gradient is it too.
  Matrix gU;
  Vector gtheta;
  ShootingForm(p).ReducedGradient(w.U, w.theta, gU, gtheta);
  auto near = [](const Matrix& a, const Matrix& b) { return (a - b).cwiseAbs().maxCoeff() <= 1e-10 * std::max(1.0, b.cwiseAbs().maxCoeff()); };
  EXPECT_TRUE(near(w.grad_U, gU));
  EXPECT_TRUE(near(w.grad_theta, gtheta));
  EXPECT_FALSE(near(w.policy_grad_U, gU)) << "the gains change the gradient's coordinates";
  for (int t = 0; t < p.horizon(); ++t) {
    w.K[t].setZero();
    w.M[t].setZero();
  }
  pddp::ReducedGradient(p, w);
  EXPECT_TRUE(near(w.policy_grad_U, gU));
  EXPECT_TRUE(near(w.policy_grad_theta, gtheta));
}

}  // namespace
}  // namespace ocp
