// BoxQp's projected-Newton iteration (box_qp.h, the same steps and tolerances) at a compile-time
// size, for the fixed-size backward pass: no dynamic matrices. The free set is a mask and the
// reduced Hessian H_ff is factored in place as the masked matrix (H_ij where i and j are free,
// δ_ij otherwise), whose Cholesky factor holds H_ff's and whose solves leave clamped rows at 0.
#pragma once

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "box_qp.h"

namespace ocp {

template <int N>
class FixedBoxQp {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;

  // As BoxQp::Solve, for a caller that has found the unconstrained minimiser outside the box or
  // H not positive definite (BoxQp's first trial): x is the warm start (projected first).
  bool Solve(const Mat& H, const Vec& g, const Vec& lower, const Vec& upper, Vec& x) {
    x = x.cwiseMax(lower).cwiseMin(upper);
    for (int iteration = 1; iteration <= options_.max_iterations; ++iteration) {
      UpdateFreeSet(H, g, lower, upper, x);
      if (!FactorFree(H)) return false;
      if (free_count_ == 0) return true;
      Vec rhs;
      double free_gradient = 0.0;
      for (int i = 0; i < N; ++i) {
        rhs[i] = free_[i] ? grad_[i] : 0.0;
        free_gradient = std::max(free_gradient, std::abs(rhs[i]));
      }
      if (free_gradient < options_.gradient_tolerance) return true;
      llt_.solveInPlace(rhs);
      const Vec step = -rhs;
      // Projected backtracking line search on the quadratic.
      const double value = Objective(H, g, x);
      double alpha = 1.0;
      bool accepted = false;
      Vec trial;
      while (alpha >= options_.min_step) {
        trial = (x + alpha * step).cwiseMax(lower).cwiseMin(upper);
        const double decrease = grad_.dot(trial - x);
        if (Objective(H, g, trial) <= value + options_.armijo * decrease) {
          accepted = true;
          break;
        }
        alpha *= options_.backtracking;
      }
      if (!accepted) return true;  // no further decrease possible at machine precision
      const double moved = (trial - x).cwiseAbs().maxCoeff();
      x = trial;
      if (moved < 1e-15 * (1.0 + x.cwiseAbs().maxCoeff())) break;
    }
    UpdateFreeSet(H, g, lower, upper, x);
    return FactorFree(H);
  }

  // After a successful Solve: −H_ff⁻¹ B_f in the free rows, 0 in the clamped ones.
  template <int C>
  Eigen::Matrix<double, N, C> FreeGains(const Eigen::Matrix<double, N, C>& B) const {
    Eigen::Matrix<double, N, C> K;
    for (int i = 0; i < N; ++i) K.row(i) = free_[i] ? Eigen::Matrix<double, 1, C>(-B.row(i)) : Eigen::Matrix<double, 1, C>::Zero();
    llt_.solveInPlace(K);
    return K;
  }

 private:
  void UpdateFreeSet(const Mat& H, const Vec& g, const Vec& lower, const Vec& upper, const Vec& x) {
    grad_.noalias() = H * x;
    grad_ += g;
    free_count_ = 0;
    for (int i = 0; i < N; ++i) {
      const bool clamped = (x[i] <= lower[i] && grad_[i] > 0.0) || (x[i] >= upper[i] && grad_[i] < 0.0);
      free_[i] = !clamped;
      free_count_ += free_[i];
    }
  }
  bool FactorFree(const Mat& H) {
    Mat masked;
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < N; ++i) masked(i, j) = free_[i] && free_[j] ? H(i, j) : (i == j ? 1.0 : 0.0);
    llt_.compute(masked);
    return llt_.info() == Eigen::Success;
  }
  static double Objective(const Mat& H, const Vec& g, const Vec& x) { return 0.5 * x.dot(H * x) + g.dot(x); }

  BoxQp::Options options_;
  bool free_[N] = {};
  int free_count_ = 0;
  Vec grad_ = Vec::Zero();
  Eigen::LLT<Mat> llt_{N};
};

}  // namespace ocp
