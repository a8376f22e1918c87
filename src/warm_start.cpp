#include "ocp/warm_start.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

namespace ocp {

namespace {

// Feedback of one LQ backward pass over `stages` identical stages in deviation coordinates
// (δx, δu) about (x̄, ū): δx⁺ = A δx + B δu + d, stage cost ½[δx;δu]ᵀ H [δx;δu] + gᵀ[δx;δu],
// final cost ½ δxᵀ P δx + pᵀ δx. Gains per stage, first stage first.
struct TailFeedback {
  std::vector<Vector> k;  // feedforward, nu
  std::vector<Matrix> K;  // feedback, nu × nx
};

TailFeedback LqTail(const Matrix& A, const Matrix& B, const Vector& d, const Matrix& H, const Vector& g, Matrix P,
                    Vector p, int stages) {
  const int nx = static_cast<int>(A.rows()), nu = static_cast<int>(B.cols());
  TailFeedback tail;
  tail.k.assign(stages, Vector::Zero(nu));
  tail.K.assign(stages, Matrix::Zero(nu, nx));
  for (int t = stages - 1; t >= 0; --t) {
    const Vector pd = p + P * d;
    const Vector Qx = g.head(nx) + A.transpose() * pd, Qu = g.tail(nu) + B.transpose() * pd;
    const Matrix Qxx = H.topLeftCorner(nx, nx) + A.transpose() * P * A;
    Matrix Quu = H.bottomRightCorner(nu, nu) + B.transpose() * P * B;
    const Matrix Qux = H.bottomLeftCorner(nu, nx) + B.transpose() * P * A;
    // A cost that is not convex in u here: Q_uu shifted by 1e-8·(1 + ‖Q_uu‖)·10^k, the first k
    // that makes it positive definite.
    Eigen::LLT<Matrix> llt(Quu);
    for (double mu = 1e-8 * (1.0 + Quu.norm()); llt.info() != Eigen::Success && mu < 1e8; mu *= 10.0) {
      llt.compute(Quu + mu * Matrix::Identity(nu, nu));
    }
    if (llt.info() != Eigen::Success) return tail;  // no usable model: the tail holds ū
    tail.k[t] = -llt.solve(Qu);
    tail.K[t] = -llt.solve(Qux);
    P = Qxx + Qux.transpose() * tail.K[t];
    P = 0.5 * (P + P.transpose()).eval();
    p = Qx + Qux.transpose() * tail.k[t];
  }
  return tail;
}

Vector Clamp(const Vector& v, const Bounds& b) { return v.cwiseMax(b.lower).cwiseMin(b.upper); }

// The target's definition with the solution's θ, within the target's bounds (if the sizes agree).
ProblemDefinition WithCarriedTheta(const Problem& target, const SolveReport& solution) {
  ProblemDefinition d = target.definition();
  if (solution.theta.size() == target.np()) d.theta = Clamp(solution.theta, target.theta_bounds());
  return d;
}

}  // namespace

Problem ResampledStart(const Problem& fine, const SolveReport& coarse) {
  ProblemDefinition d = WithCarriedTheta(fine, coarse);
  const int Tf = fine.horizon(), Tc = static_cast<int>(coarse.controls.cols());
  // Controls: the coarse stage whose interval holds the fine stage's midpoint.
  d.initial_controls.resize(fine.nu(), Tf);
  for (int t = 0; t < Tf; ++t) {
    const int c = std::min(Tc - 1, static_cast<int>((t + 0.5) * Tc / Tf));
    d.initial_controls.col(t) = coarse.controls.col(c);
  }
  for (int t = 0; t < Tf; ++t) {  // within this grid's bounds (per-stage bounds may differ)
    d.initial_controls.col(t) = Clamp(d.initial_controls.col(t), fine.control_bounds(t));
  }
  // States: linear in time between the coarse nodes.
  if (coarse.states.cols() == Tc + 1) {
    d.initial_states.resize(fine.nx(), Tf + 1);
    for (int t = 0; t <= Tf; ++t) {
      const double s = static_cast<double>(t) * Tc / Tf;
      const int i = std::min(Tc - 1, static_cast<int>(std::floor(s)));
      const double a = s - i;
      d.initial_states.col(t) = (1.0 - a) * coarse.states.col(i) + a * coarse.states.col(i + 1);
    }
  }
  return Problem(std::move(d));
}

Problem ExtendedStart(const Problem& longer, const SolveReport& shorter) {
  const int nx = longer.nx(), nu = longer.nu(), Tl = longer.horizon();
  const int Ts = static_cast<int>(shorter.controls.cols());
  if (Ts < 1 || Ts >= Tl || shorter.controls.rows() != nu) {
    throw InvalidProblemError("horizon", "a horizon extension needs a solution over 1.." + std::to_string(Tl - 1) +
                                             " stages with nu = " + std::to_string(nu) + " controls, got " +
                                             std::to_string(shorter.controls.rows()) + " x " + std::to_string(Ts));
  }
  ProblemDefinition d = WithCarriedTheta(longer, shorter);
  const Vector& theta = d.theta;

  Matrix U(nu, Tl), X(nx, Tl + 1);
  U.leftCols(Ts) = shorter.controls;
  // The short solution's own states: re-rolling its controls out over a long unstable arc (a
  // pole held upright for seconds) would not reproduce them.
  if (shorter.states.rows() == nx && shorter.states.cols() == Ts + 1) {
    X.leftCols(Ts + 1) = shorter.states;
  } else {
    longer.InitialState(theta, X.col(0));
    for (int t = 0; t < Ts; ++t) longer.dynamics(t).Evaluate(X.col(t), U.col(t), theta, X.col(t + 1));
  }

  // The tail's LQ model at (x̄, ū), stage Ts.
  const Vector x_bar = X.col(Ts), u_bar = U.col(Ts - 1);
  Vector x_next(nx), g(nx + nu), gT(nx);
  Matrix J(nx, nx + nu), H(nx + nu, nx + nu), HT(nx, nx);
  longer.dynamics(Ts).JacobianWrtStateControl(x_bar, u_bar, theta, x_next, J);
  longer.stage_cost(Ts).GradientAndHessianWrtStateControl(x_bar, u_bar, theta, g, H);
  longer.terminal_cost().GradientAndHessianWrtStateControl(x_bar, Vector(), theta, gT, HT);
  const TailFeedback tail =
      LqTail(J.leftCols(nx), J.rightCols(nu), x_next - x_bar, H, g, HT, gT, Tl - Ts);

  bool finite = X.leftCols(Ts + 1).allFinite() && U.leftCols(Ts).allFinite();
  for (int t = Ts; t < Tl; ++t) {
    const int i = t - Ts;
    U.col(t) = finite ? Clamp(u_bar + tail.k[i] + tail.K[i] * (X.col(t) - x_bar), longer.control_bounds(t))
                      : Clamp(u_bar, longer.control_bounds(t));
    if (finite) longer.dynamics(t).Evaluate(X.col(t), U.col(t), theta, X.col(t + 1));
    if (!finite || !X.col(t + 1).allFinite()) {  // a tail that blows up: hold (x̄, ū) from here on
      finite = false;
      X.col(t + 1) = x_bar;
    }
  }
  d.initial_controls = U;
  d.initial_states = X;
  return Problem(std::move(d));
}

}  // namespace ocp
