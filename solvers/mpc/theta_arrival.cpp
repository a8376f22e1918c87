#include "mpc/theta_arrival.h"

#include <Eigen/Eigenvalues>

namespace ocp {
namespace {

// The positive semidefinite part of a symmetric matrix (round-off can leave an information
// difference slightly indefinite).
Matrix PositivePart(const Matrix& symmetric) {
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(0.5 * (symmetric + symmetric.transpose()));
  return eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).asDiagonal() * eigen.eigenvectors().transpose();
}

}  // namespace

bool ThetaArrivalOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (!(forgetting > 0.0 && forgetting <= 1.0)) return fail("theta_forgetting must lie in (0, 1]");
  if (!(change_detection_ratio > 1.0)) return fail("change_detection_ratio must be > 1");
  return true;
}

ThetaArrival::ThetaArrival(ThetaArrivalOptions options, int np, int window)
    : options_(options), window_(window), information_(Matrix::Zero(np, np)) {
  std::string why;
  if (!options_.IsValid(&why)) throw InvalidProblemError("theta_arrival", why);
}

Matrix ThetaArrival::Root() const {
  if (information_.size() == 0 || information_.isZero(0.0)) return Matrix();
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(0.5 * (information_ + information_.transpose()));
  return eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() * eigen.eigenvectors().transpose();
}

std::string ThetaArrival::Update(int k, int h, const EstimationWindow& data_window, const Matrix& states,
                                 const Vector& theta) {
  if (!options_.carry || h != window_) return "";  // only a full window has a first stage that leaves
  try {
    Accumulate(k, h, data_window, states, theta);
  } catch (const InvalidProblemError& e) {
    return std::string("arrival cost kept (") + e.what() + "); ";
  }
  return "";
}

void ThetaArrival::Accumulate(int k, int h, const EstimationWindow& data_window, const Matrix& states,
                              const Vector& theta) {
  const LeastSquaresForm form(data_window);
  const double fit = form.Objective(states, theta);
  if (typical_fit_ >= 0.0 && fit > options_.change_detection_ratio * typical_fit_ + 1e-9) {
    information_.setZero();
    resumes_ = k + h;
    typical_fit_ = -1.0;
  }
  typical_fit_ = typical_fit_ < 0.0 || k < resumes_ ? fit : 0.9 * typical_fit_ + 0.1 * fit;
  if (k < resumes_) return;
  const Matrix window = form.ThetaInformation(states, theta);
  information_ = options_.forgetting * (information_ + PositivePart(window) / h);
}

}  // namespace ocp
