#include "mpc/joint_problem_models.h"

namespace ocp {
namespace {

// Per-thread scratch for a wrapped cost's derivatives (the same size at every call of a solve).
Vector& ScratchVector(int n) {
  thread_local Vector v;
  v.resize(n);
  return v;
}
Matrix& ScratchMatrix(int n) {
  thread_local Matrix m;
  m.resize(n, n);
  return m;
}

}  // namespace

// ---- PaddedDynamics -----------------------------------------------------------------------------

PaddedDynamics::PaddedDynamics(std::shared_ptr<const DynamicsModel> base, int extra_parameters)
    : DynamicsModel(base->nx(), base->nu(), base->np() + extra_parameters), base_(std::move(base)) {}

void PaddedDynamics::Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                              VectorRef x_next) const {
  base_->Evaluate(x, u, p.head(base_->np()), x_next);
}
void PaddedDynamics::Jacobian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                              VectorRef x_next, MatrixRef jacobian) const {
  jacobian.setZero();
  base_->Jacobian(x, u, p.head(base_->np()), x_next, jacobian.leftCols(base_->nz()));
}
void PaddedDynamics::WeightedHessian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                     const ConstVectorRef& lambda, MatrixRef hessian) const {
  hessian.setZero();
  base_->WeightedHessian(x, u, p.head(base_->np()), lambda, hessian.topLeftCorner(base_->nz(), base_->nz()));
}

// ---- ResetDynamics ------------------------------------------------------------------------------

ResetDynamics::ResetDynamics(Vector target, int nu, int np)
    : DynamicsModel(static_cast<int>(target.size()), nu, np), target_(std::move(target)) {}

void ResetDynamics::Evaluate(const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef&,
                             VectorRef x_next) const {
  x_next = target_;
}
void ResetDynamics::Jacobian(const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef&, VectorRef x_next,
                             MatrixRef jacobian) const {
  x_next = target_;
  jacobian.setZero();
}
void ResetDynamics::WeightedHessian(const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef&,
                                    const ConstVectorRef&, MatrixRef hessian) const {
  hessian.setZero();
}

// ---- AugmentedCost ------------------------------------------------------------------------------

AugmentedCost::AugmentedCost(std::shared_ptr<const CostModel> base, int nx, int nu, int np_base, int np_total,
                             Vector x_target, Vector x_weight, Vector theta_target, Vector theta_weight,
                             const Matrix& theta_information)
    : CostModel(nx, nu, np_total),
      base_(std::move(base)),
      q_(np_base),
      xt_(std::move(x_target)),
      wx_(std::move(x_weight)),
      tt_(std::move(theta_target)) {
  if (theta_weight.size()) {
    pi_ = Matrix::Zero(q_, q_);
    pi_.diagonal() = theta_weight.array().square().matrix();
    if (theta_information.size()) pi_ += theta_information;
  }
}

double AugmentedCost::Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p) const {
  double v = base_ ? base_->Evaluate(x, u, p.head(q_)) : 0.0;
  if (wx_.size()) v += 0.5 * (wx_.array() * (x - xt_).array()).square().sum();
  for (int i = 0; i < pi_.rows(); ++i)  // without temporaries: evaluated in every iteration
    for (int j = 0; j < pi_.cols(); ++j) v += 0.5 * (p[i] - tt_[i]) * pi_(i, j) * (p[j] - tt_[j]);
  return v;
}

double AugmentedCost::Gradient(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                               VectorRef g) const {
  g.setZero();
  if (base_) {
    Vector& gb = ScratchVector(base_->nz());
    base_->Gradient(x, u, p.head(q_), gb);
    g.head(base_->nz()) = gb;
  }
  if (wx_.size()) g.head(nx()) += (wx_.array().square() * (x - xt_).array()).matrix();
  for (int i = 0; i < pi_.rows(); ++i)
    for (int j = 0; j < pi_.cols(); ++j) g[nx() + nu() + i] += pi_(i, j) * (p[j] - tt_[j]);
  return Evaluate(x, u, p);
}

double AugmentedCost::GradientAndHessian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                         VectorRef g, MatrixRef H) const {
  H.setZero();
  if (base_) {
    Matrix& hb = ScratchMatrix(base_->nz());
    Vector& gb = ScratchVector(base_->nz());
    base_->GradientAndHessian(x, u, p.head(q_), gb, hb);
    H.topLeftCorner(base_->nz(), base_->nz()) = hb;
  }
  for (int i = 0; i < wx_.size(); ++i) H(i, i) += wx_[i] * wx_[i];
  if (pi_.size()) H.block(nx() + nu(), nx() + nu(), q_, q_) += pi_;
  return Gradient(x, u, p, g);
}

DerivativeSource AugmentedCost::derivative_source() const {
  return base_ ? base_->derivative_source() : DerivativeSource::kAnalytic;
}

}  // namespace ocp
