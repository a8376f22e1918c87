// Box QP: KKT conditions at the returned point on random problems, and the unbounded case; the
// fixed-size iteration of the fixed-size backward pass against the dynamic one.
#include "ddp/box_qp.h"
#include "ddp/box_qp_fixed.h"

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

// FixedBoxQp<N> runs BoxQp's iteration at a compile-time size: the same minimiser from the
// same warm start, and gains −H_ff⁻¹B in the free rows, 0 in the clamped ones.
template <int N>
void CompareFixedWithDynamic(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  int binding = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Mat A = Mat::NullaryExpr([&] { return normal(rng); });
    const Mat H = A * A.transpose() + 0.1 * Mat::Identity();
    const Vec g = 3.0 * Vec::NullaryExpr([&] { return normal(rng); });
    const Vec lower = -Vec::NullaryExpr([&] { return std::abs(normal(rng)); });
    const Vec upper = Vec::NullaryExpr([&] { return std::abs(normal(rng)); });
    const Vec start = 0.5 * Vec::NullaryExpr([&] { return normal(rng); });
    const Eigen::Matrix<double, N, 3> B = Eigen::Matrix<double, N, 3>::NullaryExpr([&] { return normal(rng); });
    BoxQp dynamic;
    Vector x_dynamic = start;
    ASSERT_TRUE(dynamic.Solve(H, g, lower, upper, x_dynamic));
    FixedBoxQp<N> fixed;
    Vec x_fixed = start;
    ASSERT_TRUE(fixed.Solve(H, g, lower, upper, x_fixed));
    EXPECT_LT((x_fixed - x_dynamic).cwiseAbs().maxCoeff(), 1e-12) << "N = " << N << ", trial " << trial;
    const auto& free = dynamic.free_indices();
    binding += static_cast<int>(free.size()) < N;
    Matrix K_dynamic = Matrix::Zero(N, 3);
    for (int j = 0; j < 3; ++j) {
      Vector column(free.size());
      for (std::size_t i = 0; i < free.size(); ++i) column[i] = -B(free[i], j);
      dynamic.free_factor().solveInPlace(column);
      for (std::size_t i = 0; i < free.size(); ++i) K_dynamic(free[i], j) = column[i];
    }
    EXPECT_LT((fixed.FreeGains(B) - K_dynamic).cwiseAbs().maxCoeff(), 1e-10) << "N = " << N << ", trial " << trial;
  }
  EXPECT_GT(binding, 50) << "most trials have a bound active";
}

TEST(BoxQp, FixedSizeIterationMatchesTheDynamicOne) {
  std::mt19937 rng(7);
  CompareFixedWithDynamic<1>(rng);
  CompareFixedWithDynamic<3>(rng);
  CompareFixedWithDynamic<4>(rng);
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
