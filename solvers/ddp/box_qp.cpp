#include "box_qp.h"

#include <cmath>

namespace ocp {
namespace {
double Objective(const Matrix& H, const Vector& g, const Vector& x) { return 0.5 * x.dot(H * x) + g.dot(x); }
}  // namespace

// grad = H x + g; a component is clamped if it sits on a bound and the gradient pushes outward.
void BoxQp::UpdateFreeSet(const Matrix& H, const Vector& g, const Vector& lower, const Vector& upper, const Vector& x) {
  grad_.noalias() = H * x;
  grad_ += g;
  free_.clear();
  for (int i = 0; i < n_; ++i) {
    const bool clamped = (x[i] <= lower[i] && grad_[i] > 0.0) || (x[i] >= upper[i] && grad_[i] < 0.0);
    if (!clamped) free_.push_back(i);
  }
}

bool BoxQp::FactorFree(const Matrix& H) {
  const int nf = static_cast<int>(free_.size());
  if (nf == n_) {
    llt_.compute(H);
  } else {
    H_free_.resize(nf, nf);
    for (int i = 0; i < nf; ++i)
      for (int j = 0; j < nf; ++j) H_free_(i, j) = H(free_[i], free_[j]);
    llt_.compute(H_free_);
  }
  return llt_.info() == Eigen::Success;
}

bool BoxQp::Solve(const Matrix& H, const Vector& g, const Vector& lower, const Vector& upper, Vector& x) {
  n_ = g.size();
  x = x.cwiseMax(lower).cwiseMin(upper);
  free_.clear();
  iterations_ = 0;
  const bool unbounded = (lower.array() == -INFINITY).all() && (upper.array() == INFINITY).all();
  if (unbounded) {  // one Newton step, no active set
    for (int i = 0; i < n_; ++i) free_.push_back(i);
    if (!FactorFree(H)) return false;
    x = -llt_.solve(g);
    iterations_ = 1;
    return true;
  }
  grad_.resize(n_);
  step_.resize(n_);
  for (iterations_ = 1; iterations_ <= options_.max_iterations; ++iterations_) {
    UpdateFreeSet(H, g, lower, upper, x);
    if (!FactorFree(H)) return false;
    if (free_.empty()) return true;
    const int nf = static_cast<int>(free_.size());
    rhs_.resize(nf);
    double free_gradient = 0.0;
    for (int i = 0; i < nf; ++i) {
      rhs_[i] = grad_[free_[i]];
      free_gradient = std::max(free_gradient, std::abs(rhs_[i]));
    }
    if (free_gradient < options_.gradient_tolerance) return true;
    llt_.solveInPlace(rhs_);
    step_.setZero();
    for (int i = 0; i < nf; ++i) step_[free_[i]] = -rhs_[i];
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
