#include "ocp/least_squares_form.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

#include "ocp/constraint_model.h"
#include "ocp/cost_model.h"
#include "ocp/initial_state_model.h"

namespace ocp {
namespace {

void Require(bool ok, const std::string& field, const std::string& why) {
  if (!ok) throw InvalidProblemError(field, why);
}

// x⁺ = F(x, u_t; θ) + w over z = (x, w, θ, x̂_0): the window's stage with w as the control.
class WindowDynamics final : public DynamicsModel {
 public:
  WindowDynamics(std::shared_ptr<const DynamicsModel> base, Vector u)
      : DynamicsModel(base->nx(), base->nx(), base->np() + base->nx()), base_(std::move(base)), u_(std::move(u)) {}
  void Evaluate(const ConstVectorRef& x, const ConstVectorRef& w, const ConstVectorRef& p,
                VectorRef x_next) const override {
    base_->Evaluate(x, u_, p.head(base_->np()), x_next);
    x_next += w;
  }
  bool EvaluateRefined(const ConstVectorRef& x, const ConstVectorRef& w, const ConstVectorRef& p, int refinement,
                       VectorRef x_next) const override {
    if (!base_->EvaluateRefined(x, u_, p.head(base_->np()), refinement, x_next)) return false;
    x_next += w;
    return true;
  }
  void Jacobian(const ConstVectorRef& x, const ConstVectorRef& w, const ConstVectorRef& p, VectorRef x_next,
                MatrixRef jacobian) const override {
    const int n = nx(), m = base_->nu(), q = base_->np();
    Matrix& Jb = Scratch(n, base_->nz());
    base_->Jacobian(x, u_, p.head(q), x_next, Jb);
    x_next += w;
    jacobian.setZero();
    jacobian.leftCols(n) = Jb.leftCols(n);
    jacobian.middleCols(n, n).setIdentity();
    jacobian.middleCols(2 * n, q) = Jb.middleCols(n + m, q);
  }
  void WeightedHessian(const ConstVectorRef& x, const ConstVectorRef&, const ConstVectorRef& p,
                       const ConstVectorRef& lambda, MatrixRef hessian) const override {
    Matrix& Hb = Scratch(base_->nz(), base_->nz());
    base_->WeightedHessian(x, u_, p.head(base_->np()), lambda, Hb);
    FromBase(Hb, hessian);
  }
  bool WeightedHessianReference(const ConstVectorRef& x, const ConstVectorRef&, const ConstVectorRef& p,
                                const ConstVectorRef& lambda, MatrixRef hessian) const override {
    Matrix& Hb = Scratch(base_->nz(), base_->nz());
    if (!base_->WeightedHessianReference(x, u_, p.head(base_->np()), lambda, Hb)) return false;
    FromBase(Hb, hessian);
    return true;
  }
  bool HasSecondDerivatives() const override { return base_->HasSecondDerivatives(); }
  DerivativeSource derivative_source() const override { return base_->derivative_source(); }

 private:
  // (x, θ) blocks of the base's z = (x, u, θ) into z = (x, w, θ, x̂_0); w enters linearly.
  void FromBase(const Matrix& Hb, MatrixRef hessian) const {
    const int n = nx(), m = base_->nu(), q = base_->np();
    hessian.setZero();
    hessian.topLeftCorner(n, n) = Hb.topLeftCorner(n, n);
    hessian.block(0, 2 * n, n, q) = Hb.block(0, n + m, n, q);
    hessian.block(2 * n, 0, q, n) = Hb.block(n + m, 0, q, n);
    hessian.block(2 * n, 2 * n, q, q) = Hb.block(n + m, n + m, q, q);
  }
  static Matrix& Scratch(int rows, int cols) {
    thread_local Matrix m;
    m.resize(rows, cols);
    return m;
  }
  std::shared_ptr<const DynamicsModel> base_;
  Vector u_;
};

// ½‖W_y (y − S x)‖² (if measured) + ½‖W_w w‖² over z = (x, w, θ').
class WindowStageCost final : public CostModel {
 public:
  WindowStageCost(int nx, int np, std::vector<int> selection, Vector y, Vector wy, Vector ww, bool measured)
      : CostModel(nx, nx, np), S_(std::move(selection)), y_(std::move(y)), wy_(std::move(wy)), ww_(std::move(ww)),
        measured_(measured) {}
  double Evaluate(const ConstVectorRef& x, const ConstVectorRef& w, const ConstVectorRef&) const override {
    double v = 0.5 * (ww_.array() * w.array()).square().sum();
    if (measured_)
      for (size_t k = 0; k < S_.size(); ++k) v += 0.5 * std::pow(wy_[k] * (y_[k] - x[S_[k]]), 2);
    return v;
  }
  double Gradient(const ConstVectorRef& x, const ConstVectorRef& w, const ConstVectorRef& p,
                  VectorRef g) const override {
    g.setZero();
    g.segment(nx(), nx()) = ww_.array().square() * w.array();
    if (measured_)
      for (size_t k = 0; k < S_.size(); ++k) g[S_[k]] -= wy_[k] * wy_[k] * (y_[k] - x[S_[k]]);
    return Evaluate(x, w, p);
  }
  double GradientAndHessian(const ConstVectorRef& x, const ConstVectorRef& w, const ConstVectorRef& p, VectorRef g,
                            MatrixRef h) const override {
    h.setZero();
    for (int i = 0; i < nx(); ++i) h(nx() + i, nx() + i) = ww_[i] * ww_[i];
    if (measured_)
      for (size_t k = 0; k < S_.size(); ++k) h(S_[k], S_[k]) += wy_[k] * wy_[k];
    return Gradient(x, w, p, g);
  }
  DerivativeSource derivative_source() const override { return DerivativeSource::kAnalytic; }

 private:
  std::vector<int> S_;
  Vector y_, wy_, ww_;
  bool measured_;
};

// ½‖W_y (y_H − S x)‖² + ½‖W_0 (x̂_0 − x̄_0)‖² + ½‖W_θ (θ − θ̄)‖² over z = (x, θ'), θ' = (θ, x̂_0).
class WindowTerminalCost final : public CostModel {
 public:
  WindowTerminalCost(int nx, int np_theta, std::vector<int> selection, Vector y, Vector wy, bool measured,
                     Vector arrival, Vector w0, Vector prior, Vector wtheta, const Matrix& prior_root)
      : CostModel(nx, 0, np_theta + nx), q_(np_theta), S_(std::move(selection)), y_(std::move(y)), wy_(std::move(wy)),
        measured_(measured), arrival_(std::move(arrival)), w0_(std::move(w0)), prior_(std::move(prior)),
        wtheta_(std::move(wtheta)), information_(Matrix::Zero(np_theta, np_theta)) {
    information_.diagonal() = wtheta_.array().square().matrix();
    if (prior_root.size()) information_.noalias() += prior_root.transpose() * prior_root;
  }
  double Evaluate(const ConstVectorRef& x, const ConstVectorRef&, const ConstVectorRef& p) const override {
    double v = 0.5 * (w0_.array() * (p.tail(nx()) - arrival_).array()).square().sum();
    for (int i = 0; i < q_; ++i)  // ½ dᵀΠd, d = θ − θ̄, without a temporary (called per iteration)
      for (int j = 0; j < q_; ++j) v += 0.5 * (p[i] - prior_[i]) * information_(i, j) * (p[j] - prior_[j]);
    if (measured_)
      for (size_t k = 0; k < S_.size(); ++k) v += 0.5 * std::pow(wy_[k] * (y_[k] - x[S_[k]]), 2);
    return v;
  }
  double Gradient(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                  VectorRef g) const override {
    g.setZero();
    if (measured_)
      for (size_t k = 0; k < S_.size(); ++k) g[S_[k]] -= wy_[k] * wy_[k] * (y_[k] - x[S_[k]]);
    for (int i = 0; i < q_; ++i) {
      g[nx() + i] = 0.0;
      for (int j = 0; j < q_; ++j) g[nx() + i] += information_(i, j) * (p[j] - prior_[j]);
    }
    g.tail(nx()) = w0_.array().square() * (p.tail(nx()) - arrival_).array();
    return Evaluate(x, u, p);
  }
  double GradientAndHessian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, VectorRef g,
                            MatrixRef h) const override {
    h.setZero();
    if (measured_)
      for (size_t k = 0; k < S_.size(); ++k) h(S_[k], S_[k]) += wy_[k] * wy_[k];
    h.block(nx(), nx(), q_, q_) = information_;
    for (int i = 0; i < nx(); ++i) h(nx() + q_ + i, nx() + q_ + i) = w0_[i] * w0_[i];
    return Gradient(x, u, p, g);
  }
  DerivativeSource derivative_source() const override { return DerivativeSource::kAnalytic; }

 private:
  int q_;
  std::vector<int> S_;
  Vector y_, wy_;
  bool measured_;
  Vector arrival_, w0_, prior_, wtheta_;
  Matrix information_;  // diag(W_θ²) + RᵀR
};

// x_0(θ') = the last nx entries of θ'.
class TrailingInitialState final : public InitialStateModel {
 public:
  TrailingInitialState(int nx, int np) : InitialStateModel(nx, np) {}
  void Evaluate(const ConstVectorRef& p, VectorRef x0) const override { x0 = p.tail(nx()); }
  void Jacobian(const ConstVectorRef& p, VectorRef x0, MatrixRef jacobian) const override {
    x0 = p.tail(nx());
    jacobian.setZero();
    jacobian.rightCols(nx()).setIdentity();
  }
  void WeightedHessian(const ConstVectorRef&, const ConstVectorRef&, MatrixRef hessian) const override {
    hessian.setZero();
  }
  DerivativeSource derivative_source() const override { return DerivativeSource::kAnalytic; }
};

}  // namespace

std::shared_ptr<const InitialStateModel> MakeTrailingInitialState(int nx, int np) {
  return std::make_shared<const TrailingInitialState>(nx, np);
}

void ValidateEstimationWindow(const EstimationWindow& w) {
  const int H = static_cast<int>(w.dynamics.size());
  Require(H >= 1, "dynamics", "the window needs at least one stage");
  for (int t = 0; t < H; ++t) Require(w.dynamics[t] != nullptr, "dynamics[" + std::to_string(t) + "]", "null model");
  const int nx = w.dynamics[0]->nx(), nu = w.dynamics[0]->nu(), np = w.dynamics[0]->np();
  for (int t = 0; t < H; ++t) {
    const auto& f = *w.dynamics[t];
    Require(f.nx() == nx && f.nu() == nu && f.np() == np, "dynamics[" + std::to_string(t) + "]",
            "sizes differ from dynamics[0]");
  }
  Require(w.controls.rows() == nu && w.controls.cols() == H, "controls",
          "must be nu x H = " + std::to_string(nu) + " x " + std::to_string(H));
  Require(w.controls.allFinite(), "controls", "non-finite entries");
  for (int i : w.measured_states) Require(i >= 0 && i < nx, "measured_states", "index " + std::to_string(i) + " out of range");
  const int ny = w.measured_states.empty() ? nx : static_cast<int>(w.measured_states.size());
  Require(w.measurements.rows() == ny && w.measurements.cols() == H + 1, "measurements",
          "must be ny x (H + 1) = " + std::to_string(ny) + " x " + std::to_string(H + 1) + ", got " +
              std::to_string(w.measurements.rows()) + " x " + std::to_string(w.measurements.cols()));
  Require(w.measured.empty() || static_cast<int>(w.measured.size()) == H + 1, "measured", "size must be H + 1");
  for (int t = 0; t <= H; ++t) {
    if (!w.measured.empty() && !w.measured[t]) continue;
    for (int k = 0; k < ny; ++k)
      Require(std::isfinite(w.measurements(k, t)),
              "measurements[" + std::to_string(k) + "][" + std::to_string(t) + "]", "non-finite measurement");
  }
  auto weight = [&](const Vector& v, int n, const std::string& field) {
    Require(v.size() == n, field, "size must be " + std::to_string(n));
    Require(v.allFinite() && (v.array() >= 0.0).all(), field, "weights must be finite and >= 0");
  };
  weight(w.measurement_weight, ny, "measurement_weight");
  weight(w.process_weight, nx, "process_weight");
  Require((w.process_weight.array() > 0.0).all(), "process_weight", "must be > 0 (use a large weight for an exact model)");
  weight(w.arrival_weight, nx, "arrival_weight");
  weight(w.theta_prior_weight, np, "theta_prior_weight");
  Require(w.theta_prior_root.size() == 0 ||
              (w.theta_prior_root.rows() == np && w.theta_prior_root.cols() == np && w.theta_prior_root.allFinite()),
          "theta_prior_root", "empty or np x np, finite");
  Require(w.arrival_state.size() == nx && w.arrival_state.allFinite(), "arrival_state", "size nx, finite");
  Require(w.theta_prior.size() == np && w.theta_prior.allFinite(), "theta_prior", "size np, finite");
  Require(w.theta_guess.size() == np && w.theta_guess.allFinite(), "theta_guess", "size np, finite");
  Require(w.x0_guess.size() == 0 || (w.x0_guess.size() == nx && w.x0_guess.allFinite()), "x0_guess",
          "empty or size nx, finite");
  std::vector<bool> known(nx, false);
  for (int i : w.known_initial_states) {
    Require(i >= 0 && i < nx, "known_initial_states", "index " + std::to_string(i) + " outside [0, nx)");
    Require(!known[i], "known_initial_states", "index " + std::to_string(i) + " given twice");
    known[i] = true;
  }
  Require(w.known_initial_states.empty() || w.x0_guess.size() == nx, "x0_guess",
          "must hold the known components' values when known_initial_states is given");
  // Both sides empty (unbounded) or a box as the Problem's bounds are checked: one side alone,
  // NaN, lower > upper or a side no value satisfies is named here (it crashed the Ceres clamp).
  if (w.theta_bounds.lower.size() != 0 || w.theta_bounds.upper.size() != 0) ValidateBounds("theta_bounds", np, w.theta_bounds);
}

LeastSquaresForm::LeastSquaresForm(EstimationWindow window) : window_(std::move(window)) {
  ValidateEstimationWindow(window_);
  nx_ = window_.dynamics[0]->nx();
  nu_ = window_.dynamics[0]->nu();
  np_ = window_.dynamics[0]->np();
  selection_ = window_.measured_states;
  if (selection_.empty())
    for (int i = 0; i < nx_; ++i) selection_.push_back(i);
}

Matrix LeastSquaresForm::Rollout(const ConstVectorRef& x0, const ConstVectorRef& theta) const {
  Matrix X(nx_, horizon() + 1);
  X.col(0) = x0;
  for (int t = 0; t < horizon(); ++t) window_.dynamics[t]->Evaluate(X.col(t), window_.controls.col(t), theta, X.col(t + 1));
  return X;
}

Matrix LeastSquaresForm::StartStates() const {
  Matrix X = MeasuredStartStates();
  for (int i : window_.known_initial_states) X(i, 0) = window_.x0_guess[i];
  return X;
}

Matrix LeastSquaresForm::MeasuredStartStates() const {
  const EstimationWindow& w = window_;
  Matrix X = Rollout(w.x0_guess.size() ? w.x0_guess : w.arrival_state, w.theta_guess);
  if (!w.start_from_measurements) return X;
  const int H = horizon();
  std::vector<int> stages;
  for (int t = 0; t <= H; ++t)
    if (measured(t)) stages.push_back(t);
  if (stages.empty()) return X;
  for (int k = 0; k < ny(); ++k) {
    const int i = selection_[k];
    for (int t = 0; t <= H; ++t) {
      // The measured stages around t (the nearest one at the ends).
      const auto after = std::lower_bound(stages.begin(), stages.end(), t);
      const int b = after == stages.end() ? stages.back() : *after;
      const int a = after == stages.begin() ? b : (after == stages.end() || *after != t ? *(after - 1) : t);
      const double s = b == a ? 0.0 : static_cast<double>(t - a) / (b - a);
      X(i, t) = (1.0 - s) * w.measurements(k, a) + s * w.measurements(k, b);
    }
  }
  return X;
}

double LeastSquaresForm::Objective(const Matrix& X, const ConstVectorRef& theta) const {
  const EstimationWindow& w = window_;
  double sum = 0.0;
  Vector next(nx_);
  for (int t = 0; t <= horizon(); ++t) {
    if (measured(t))
      for (int k = 0; k < ny(); ++k) sum += std::pow(w.measurement_weight[k] * (w.measurements(k, t) - X(selection_[k], t)), 2);
    if (t < horizon()) {
      w.dynamics[t]->Evaluate(X.col(t), w.controls.col(t), theta, next);
      sum += (w.process_weight.array() * (X.col(t + 1) - next).array()).square().sum();
    }
  }
  sum += (w.arrival_weight.array() * (X.col(0) - w.arrival_state).array()).square().sum();
  sum += (w.theta_prior_weight.array() * (theta - w.theta_prior).array()).square().sum();
  if (w.theta_prior_root.size()) sum += (w.theta_prior_root * (theta - w.theta_prior)).squaredNorm();
  return 0.5 * sum;
}

Matrix LeastSquaresForm::ThetaInformation(const Matrix& X, const ConstVectorRef& theta) const {
  const EstimationWindow& w = window_;
  const int H = horizon(), n = nx_, q = np_;
  Require(X.rows() == n && X.cols() == H + 1 && X.allFinite() && theta.size() == q && theta.allFinite(), "X, theta",
          "ThetaInformation needs finite states nx x (H + 1) and theta of size np");
  // JᵀJ is block-tridiagonal in x_0..x_H with a θ border; the states are eliminated in time
  // order. S and g are x_t's diagonal block and θ border with x_0..x_{t-1} already eliminated.
  Vector measured_information = Vector::Zero(n);
  for (int k = 0; k < ny(); ++k) measured_information[selection_[k]] += std::pow(w.measurement_weight[k], 2);
  Matrix information = Matrix::Zero(q, q);
  information.diagonal() = w.theta_prior_weight.array().square().matrix();
  if (w.theta_prior_root.size()) information += w.theta_prior_root.transpose() * w.theta_prior_root;
  Matrix S = Matrix::Zero(n, n), g = Matrix::Zero(n, q);
  S.diagonal() = w.arrival_weight.array().square().matrix();
  Matrix F(n, n + nu_ + q), B(n, 2 * n + q), BtB(2 * n + q, 2 * n + q), Sinv_E(n, n), Sinv_g(n, q);
  Vector next(n);
  for (int t = 0; t <= H; ++t) {
    if (measured(t)) S.diagonal() += measured_information;
    if (t < H) {  // the process residual W_w (x_{t+1} − F_t(x_t; θ)) on (x_t, x_{t+1}, θ)
      w.dynamics[t]->Jacobian(X.col(t), w.controls.col(t), theta, next, F);
      Require(F.allFinite(), "dynamics[" + std::to_string(t) + "]", "Jacobian not finite at the given (X, theta)");
      B.leftCols(n) = -F.leftCols(n);
      B.middleCols(n, n).setIdentity();
      B.rightCols(q) = -F.rightCols(q);
      B = w.process_weight.asDiagonal() * B;
      BtB.noalias() = B.transpose() * B;
      if (t == 0)  // known components of x_0 are not unknowns: their rows and columns go
        for (int i : w.known_initial_states) {
          BtB.row(i).setZero();
          BtB.col(i).setZero();
        }
      S += BtB.topLeftCorner(n, n);
      g += BtB.topRightCorner(n, q);
      information += BtB.bottomRightCorner(q, q);
    }
    if (t == 0)
      for (int i : w.known_initial_states) {
        S.row(i).setZero();
        S.col(i).setZero();
        g.row(i).setZero();
      }
    // S is positive semidefinite; a direction the data do not see (no measurement, no arrival
    // cost, a singular F_x) carries no information about θ either: a pseudo-inverse.
    const Eigen::SelfAdjointEigenSolver<Matrix> eigen(S);
    const double floor = 1e-12 * std::max(eigen.eigenvalues().cwiseAbs().maxCoeff(), 1e-300);
    const Vector inverse = eigen.eigenvalues().unaryExpr([floor](double v) { return v > floor ? 1.0 / v : 0.0; });
    auto solve = [&](const auto& rhs) {
      return Matrix(eigen.eigenvectors() * inverse.asDiagonal() * (eigen.eigenvectors().transpose() * rhs));
    };
    Sinv_g = solve(g);
    information.noalias() -= g.transpose() * Sinv_g;
    if (t == H) break;
    const auto E = BtB.block(0, n, n, n);  // x_t with x_{t+1}
    Sinv_E = solve(E);
    S = BtB.block(n, n, n, n);
    S.noalias() -= E.transpose() * Sinv_E;
    g = BtB.block(n, 2 * n, n, q);
    g.noalias() -= E.transpose() * Sinv_g;
  }
  return 0.5 * (information + information.transpose());
}

Problem LeastSquaresForm::ShootingProblem() const {
  const EstimationWindow& w = window_;
  const int H = horizon(), np_prime = np_ + nx_;
  ProblemDefinition def;
  def.name = w.name;
  for (int t = 0; t < H; ++t) {
    def.stages.push_back({std::make_shared<const WindowDynamics>(w.dynamics[t], w.controls.col(t)),
                          std::make_shared<const WindowStageCost>(nx_, np_prime, selection_, w.measurements.col(t),
                                                                  w.measurement_weight, w.process_weight, measured(t))});
  }
  def.terminal_cost = std::make_shared<const WindowTerminalCost>(
      nx_, np_, selection_, w.measurements.col(H), w.measurement_weight, measured(H), w.arrival_state,
      w.arrival_weight, w.theta_prior, w.theta_prior_weight, w.theta_prior_root);
  def.initial_state = std::make_shared<const TrailingInitialState>(nx_, np_prime);
  const Matrix start = StartStates();
  def.theta.resize(np_prime);
  def.theta << w.theta_guess, start.col(0);
  Vector lower = Vector::Constant(np_prime, -INFINITY), upper = Vector::Constant(np_prime, INFINITY);
  if (w.theta_bounds.size()) {
    lower.head(np_) = w.theta_bounds.lower;
    upper.head(np_) = w.theta_bounds.upper;
  }
  for (int i : w.known_initial_states) lower[np_ + i] = upper[np_ + i] = w.x0_guess[i];
  def.theta_bounds = Bounds::Box(lower, upper);
  // w_t = x̃_{t+1} − F_t(x̃_t; θ guess): the rollout of (θ guess, x̃_0, w) is the start x̃ (zero
  // when x̃ is the plain rollout); states-as-variables solvers take x̃ itself.
  def.initial_controls = Matrix::Zero(nx_, H);
  if (w.start_from_measurements) {
    Vector next(nx_);
    for (int t = 0; t < H; ++t) {
      w.dynamics[t]->Evaluate(start.col(t), w.controls.col(t), w.theta_guess, next);
      def.initial_controls.col(t) = start.col(t + 1) - next;
    }
    def.initial_states = start;
  }
  def.least_squares_window = std::make_shared<const EstimationWindow>(w);
  def.time_step = w.time_step;
  return Problem(std::move(def));
}

}  // namespace ocp
