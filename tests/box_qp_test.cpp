// Box QP: KKT conditions at the returned point on random problems, and the unbounded case.
#include "ddp/box_qp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ocp {
namespace {

TEST(BoxQp, SatisfiesKktOnRandomProblems) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 6;
    Matrix A = Matrix::NullaryExpr(n, n, [&] { return normal(rng); });
    const Matrix H = A * A.transpose() + 0.1 * Matrix::Identity(n, n);
    const Vector g = 3.0 * Vector::NullaryExpr(n, [&] { return normal(rng); });
    const Vector lower = -Vector::NullaryExpr(n, [&] { return std::abs(normal(rng)); });
    const Vector upper = Vector::NullaryExpr(n, [&] { return std::abs(normal(rng)); });
    Vector x = Vector::Zero(n);
    BoxQp qp;
    ASSERT_TRUE(qp.Solve(H, g, lower, upper, x));
    const Vector grad = H * x + g;
    for (int i = 0; i < n; ++i) {
      ASSERT_GE(x[i], lower[i]);
      ASSERT_LE(x[i], upper[i]);
      if (x[i] > lower[i] + 1e-12 && x[i] < upper[i] - 1e-12) {
        EXPECT_NEAR(grad[i], 0.0, 1e-9) << "free " << i;
      }
      if (x[i] <= lower[i] + 1e-12) {
        EXPECT_GE(grad[i], -1e-9) << "at lower " << i;
      }
      if (x[i] >= upper[i] - 1e-12) {
        EXPECT_LE(grad[i], 1e-9) << "at upper " << i;
      }
    }
  }
}

TEST(BoxQp, UnboundedIsOneNewtonStepAndIndefiniteFails) {
  const Matrix H = (Matrix(2, 2) << 2.0, 0.5, 0.5, 1.0).finished();
  const Vector g = (Vector(2) << 1.0, -1.0).finished();
  const Vector inf = Vector::Constant(2, INFINITY);
  Vector x = Vector::Zero(2);
  BoxQp qp;
  ASSERT_TRUE(qp.Solve(H, g, -inf, inf, x));
  EXPECT_LT((H * x + g).norm(), 1e-14);
  EXPECT_TRUE(qp.all_free());
  const Matrix indefinite = (Matrix(2, 2) << 1.0, 0.0, 0.0, -1.0).finished();
  EXPECT_FALSE(qp.Solve(indefinite, g, -inf, inf, x));
}

}  // namespace
}  // namespace ocp
