// The reduced gradient by the adjoint recursion equals central finite differences of J(U, θ)
// on every task.
#include "ocp/shooting_form.h"

#include <gtest/gtest.h>

#include <random>

#include "problems/registry.h"

namespace ocp {
namespace {

class ShootingFormTasks : public ::testing::TestWithParam<std::string> {};

TEST_P(ShootingFormTasks, AdjointGradientMatchesFiniteDifferences) {
  const ShootingForm form(tasks::FindTask(GetParam()).make({20, Integrator::kRK4}));
  const Problem& p = form.problem();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Matrix U = p.initial_controls() + 0.3 * Matrix::NullaryExpr(p.nu(), p.horizon(), [&] { return unit(rng); });
  const Vector theta = p.nominal_theta();
  Matrix gU;
  Vector gtheta;
  const double J = form.ReducedGradient(U, theta, gU, gtheta);
  ASSERT_TRUE(std::isfinite(J));
  Matrix X;
  ASSERT_TRUE(form.Rollout(U, theta, X));
  EXPECT_NEAR(J, form.Cost(X, U, theta), 1e-12 * (1 + std::abs(J)));

  auto cost = [&](const Matrix& Uc, const Vector& th) {
    Matrix Xc;
    EXPECT_TRUE(form.Rollout(Uc, th, Xc));
    return form.Cost(Xc, Uc, th);
  };
  double worst = 0.0, scale = 1.0;
  for (int t = 0; t < p.horizon(); ++t) {
    for (int i = 0; i < p.nu(); ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(U(i, t)));
      Matrix Up = U, Um = U;
      Up(i, t) += h;
      Um(i, t) -= h;
      const double fd = (cost(Up, theta) - cost(Um, theta)) / (2 * h);
      worst = std::max(worst, std::abs(fd - gU(i, t)));
      scale = std::max(scale, std::abs(fd));
    }
  }
  for (int j = 0; j < p.np(); ++j) {
    const double h = 1e-6 * std::abs(theta[j]);
    Vector tp = theta, tm = theta;
    tp[j] += h;
    tm[j] -= h;
    const double fd = (cost(U, tp) - cost(U, tm)) / (2 * h);
    worst = std::max(worst, std::abs(fd - gtheta[j]) * std::abs(theta[j]));  // error in d J / d log θ
    scale = std::max(scale, std::abs(fd * theta[j]));
  }
  EXPECT_LT(worst / scale, 1e-6) << "worst absolute error " << worst << ", scale " << scale;
}

INSTANTIATE_TEST_SUITE_P(AllTasks, ShootingFormTasks, ::testing::Values("lqr", "pendulum", "cartpole", "acrobot", "quadrotor", "brachistochrone", "switched_lq"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace ocp
