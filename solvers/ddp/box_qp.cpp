#include "box_qp.h"

#include <cmath>

namespace ocp {
void BoxQp::Reserve(Eigen::Index n) {
  if (n == capacity_) return;
  capacity_ = n;
  // Built in place (reserve first): copying a never-computed Eigen::LLT reads its
  // uninitialised status field, which UBSan rightly rejects.
  llt_by_size_.clear();
  llt_by_size_.reserve(n + 1);
  H_by_size_.clear();
  H_by_size_.reserve(n + 1);
  for (Eigen::Index k = 0; k <= n; ++k) {
    llt_by_size_.emplace_back(k);
    H_by_size_.emplace_back(k, k);
  }
  free_.reserve(n);
  grad_.resize(n);
  step_.resize(n);
  trial_.resize(n);
  rhs_.resize(n);
  Hx_.resize(n);
}

double BoxQp::Objective(const Eigen::Ref<const Matrix>& H, const ConstVectorRef& g, const ConstVectorRef& x) {
  Hx_.noalias() = H * x;
  return 0.5 * x.dot(Hx_) + g.dot(x);
}

// grad = H x + g; a component is clamped if it sits on a bound and the gradient pushes outward.
void BoxQp::UpdateFreeSet(const Eigen::Ref<const Matrix>& H, const ConstVectorRef& g, const ConstVectorRef& lower, const ConstVectorRef& upper, const ConstVectorRef& x) {
  grad_.noalias() = H * x;
  grad_ += g;
  free_.clear();
  for (int i = 0; i < n_; ++i) {
    const bool clamped = (x[i] <= lower[i] && grad_[i] > 0.0) || (x[i] >= upper[i] && grad_[i] < 0.0);
    if (!clamped) free_.push_back(i);
  }
}

bool BoxQp::FactorFree(const Eigen::Ref<const Matrix>& H) {
  const int nf = static_cast<int>(free_.size());
  Matrix& H_free = H_by_size_[nf];
  for (int i = 0; i < nf; ++i)
    for (int j = 0; j < nf; ++j) H_free(i, j) = H(free_[i], free_[j]);
  Eigen::LLT<Matrix>& llt = llt_by_size_[nf];
  llt.compute(H_free);
  return llt.info() == Eigen::Success;
}

bool BoxQp::Solve(const Eigen::Ref<const Matrix>& H, const ConstVectorRef& g, const ConstVectorRef& lower, const ConstVectorRef& upper, Vector& x) {
  n_ = g.size();
  Reserve(n_);
  x = x.cwiseMax(lower).cwiseMin(upper);
  free_.clear();
  iterations_ = 0;
  // Fast path, and the whole answer when no bound binds: the unconstrained minimiser, if it is
  // feasible, solves the QP (the usual case for most DDP stages).
  // (If H itself is not positive definite, the active-set iteration below may still find a
  // free set on which it is.)
  for (int i = 0; i < n_; ++i) free_.push_back(i);
  if (FactorFree(H)) {
    trial_ = -g;
    free_factor().solveInPlace(trial_);
    iterations_ = 1;
    if ((trial_.array() >= lower.array()).all() && (trial_.array() <= upper.array()).all()) {
      x = trial_;
      return true;
    }
  }
  for (iterations_ = 1; iterations_ <= options_.max_iterations; ++iterations_) {
    UpdateFreeSet(H, g, lower, upper, x);
    if (!FactorFree(H)) return false;
    if (free_.empty()) return true;
    const int nf = static_cast<int>(free_.size());
    auto rhs = rhs_.head(nf);
    double free_gradient = 0.0;
    for (int i = 0; i < nf; ++i) {
      rhs[i] = grad_[free_[i]];
      free_gradient = std::max(free_gradient, std::abs(rhs[i]));
    }
    if (free_gradient < options_.gradient_tolerance) return true;
    free_factor().solveInPlace(rhs);
    step_.setZero();
    for (int i = 0; i < nf; ++i) step_[free_[i]] = -rhs[i];
    // Projected backtracking line search on the quadratic.
    const double value = Objective(H, g, x);
    double alpha = 1.0;
    bool accepted = false;
    while (alpha >= options_.min_step) {
      trial_ = (x + alpha * step_).cwiseMax(lower).cwiseMin(upper);
      const double decrease = grad_.dot(trial_ - x);
      if (Objective(H, g, trial_) <= value + options_.armijo * decrease) {
        accepted = true;
        break;
      }
      alpha *= options_.backtracking;
    }
    if (!accepted) return true;  // no further decrease possible at machine precision
    const double moved = (trial_ - x).cwiseAbs().maxCoeff();
    x = trial_;
    if (moved < 1e-15 * (1.0 + x.cwiseAbs().maxCoeff())) break;
  }
  // Final active set and factor at the returned point.
  UpdateFreeSet(H, g, lower, upper, x);
  return FactorFree(H);
}

}  // namespace ocp
