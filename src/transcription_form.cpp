#include "ocp/transcription_form.h"

#include <algorithm>
#include <cmath>

#include "ocp/shooting_form.h"

namespace ocp {

TranscriptionForm::TranscriptionForm(Problem problem)
    : problem_(std::move(problem)),
      nx_(problem_.nx()),
      nu_(problem_.nu()),
      np_(problem_.np()),
      horizon_(problem_.horizon()),
      nc_(problem_.num_terminal_constraints()),
      ng_(problem_.total_path_constraints() + problem_.num_terminal_inequalities()),
      n_(horizon_ * (nx_ + nu_) + nx_ + np_ + ng_),
      m_((horizon_ + 1) * nx_ + nc_ + ng_) {
  const int nz = nx_ + nu_ + np_;
  // Block t < T: stage t's path inequalities; block T: the terminal inequalities.
  path_start_.assign(horizon_ + 2, 0);
  int widest = std::max(nc_, problem_.num_terminal_inequalities());  // the most rows one model evaluates
  for (int t = 0; t < horizon_; ++t) {
    path_start_[t + 1] = path_start_[t] + problem_.num_path_constraints(t);
    widest = std::max(widest, problem_.num_path_constraints(t));
  }
  path_start_[horizon_ + 1] = path_start_[horizon_] + problem_.num_terminal_inequalities();
  for (int t = 0; t < horizon_; ++t) gauss_newton_hessian_ = gauss_newton_hessian_ || !problem_.dynamics(t).HasSecondDerivatives();
  f_.resize(nx_);
  g_.resize(nz);
  lambda_.resize(nx_);
  J_.resize(nx_, nz);
  H_.resize(nz, nz);
  H_cost_.resize(nz, nz);
  X0_jac_.resize(nx_, np_);
  X0_hess_.resize(np_, np_);
  theta_hessian_.resize(np_ * (np_ + 1) / 2);
  constraint_value_.resize(widest);
  constraint_jacobian_.resize(widest, nz);
  constraint_hessian_.resize(nz, nz);
  constraint_lambda_.resize(widest);
  BuildPatterns();
}

// Jacobian rows: block 0 (c_0): I on x_0, -∂x_0/∂θ on θ if x_0 depends on θ. Block t+1 (c_{t+1}),
// row by row: -F_x on x_t, -F_u on u_t, 1 on x_{t+1,i}, -F_θ on θ.
// Hessian lower triangle: per stage the (x_t, u_t) triangle, the terminal x_T triangle, then
// θ rows against each stage's (x_t, u_t) and against x_T, then the θθ triangle once. Path rows
// of stage t: ∂g_t/∂(x_t, u_t), ∂g_t/∂θ, -1 on the row's slack (slacks enter no Hessian entry);
// terminal inequality rows: ∂h/∂x_T, ∂h/∂θ, -1 on the slack (its Hessian joins the x_T triangle).
void TranscriptionForm::BuildPatterns() {
  const int th = theta_offset(), nxu = nx_ + nu_;
  for (int i = 0; i < nx_; ++i) {
    jac_rows_.push_back(i);
    jac_cols_.push_back(state_offset(0) + i);
    if (problem_.has_parametric_initial_state()) {
      for (int j = 0; j < np_; ++j) {
        jac_rows_.push_back(i);
        jac_cols_.push_back(th + j);
      }
    }
  }
  for (int t = 0; t < horizon_; ++t) {
    for (int i = 0; i < nx_; ++i) {
      const int row = (t + 1) * nx_ + i;
      for (int j = 0; j < nxu; ++j) {
        jac_rows_.push_back(row);
        jac_cols_.push_back(state_offset(t) + j);
      }
      jac_rows_.push_back(row);
      jac_cols_.push_back(state_offset(t + 1) + i);
      for (int j = 0; j < np_; ++j) {
        jac_rows_.push_back(row);
        jac_cols_.push_back(th + j);
      }
    }
  }
  // Terminal constraint rows: ∂c_T/∂x_T, ∂c_T/∂θ.
  for (int i = 0; i < nc_; ++i) {
    for (int j = 0; j < nx_ + np_; ++j) {
      jac_rows_.push_back((horizon_ + 1) * nx_ + i);
      jac_cols_.push_back(j < nx_ ? state_offset(horizon_) + j : th + j - nx_);
    }
  }
  for (int t = 0; t < horizon_; ++t) {
    for (int i = 0; i < problem_.num_path_constraints(t); ++i) {
      const int row = path_row_offset(t) + i;
      for (int j = 0; j < nxu + np_; ++j) {
        jac_rows_.push_back(row);
        jac_cols_.push_back(j < nxu ? state_offset(t) + j : th + j - nxu);
      }
      jac_rows_.push_back(row);
      jac_cols_.push_back(slack_offset(t) + i);
    }
  }
  for (int i = 0; i < problem_.num_terminal_inequalities(); ++i) {
    const int row = path_row_offset(horizon_) + i;
    for (int j = 0; j < nx_ + np_; ++j) {
      jac_rows_.push_back(row);
      jac_cols_.push_back(j < nx_ ? state_offset(horizon_) + j : th + j - nx_);
    }
    jac_rows_.push_back(row);
    jac_cols_.push_back(slack_offset(horizon_) + i);
  }
  auto add = [&](int r, int c) {
    hess_rows_.push_back(r);
    hess_cols_.push_back(c);
  };
  for (int t = 0; t < horizon_; ++t)
    for (int a = 0; a < nxu; ++a)
      for (int b = 0; b <= a; ++b) add(state_offset(t) + a, state_offset(t) + b);
  for (int a = 0; a < nx_; ++a)
    for (int b = 0; b <= a; ++b) add(state_offset(horizon_) + a, state_offset(horizon_) + b);
  for (int t = 0; t < horizon_; ++t)
    for (int i = 0; i < np_; ++i)
      for (int a = 0; a < nxu; ++a) add(th + i, state_offset(t) + a);
  for (int i = 0; i < np_; ++i)
    for (int a = 0; a < nx_; ++a) add(th + i, state_offset(horizon_) + a);
  for (int i = 0; i < np_; ++i)
    for (int j = 0; j <= i; ++j) add(th + i, th + j);
}

void TranscriptionForm::VariableBounds(Vector& lower, Vector& upper) const {
  lower.setConstant(n_, -INFINITY);
  upper.setConstant(n_, INFINITY);
  for (int t = 0; t < horizon_; ++t) {
    lower.segment(control_offset(t), nu_) = problem_.control_bounds(t).lower;
    upper.segment(control_offset(t), nu_) = problem_.control_bounds(t).upper;
    lower.segment(state_offset(t + 1), nx_) = problem_.state_bounds(t + 1).lower;
    upper.segment(state_offset(t + 1), nx_) = problem_.state_bounds(t + 1).upper;
  }
  lower.segment(theta_offset(), np_) = problem_.theta_bounds().lower;
  upper.segment(theta_offset(), np_) = problem_.theta_bounds().upper;
  upper.tail(ng_).setZero();  // s ≤ 0
}

Vector TranscriptionForm::Pack(const Matrix& X, const Matrix& U, const ConstVectorRef& theta) const {
  Vector z(n_);
  for (int t = 0; t < horizon_; ++t) {
    z.segment(state_offset(t), nx_) = X.col(t);
    z.segment(control_offset(t), nu_) = U.col(t);
  }
  z.segment(state_offset(horizon_), nx_) = X.col(horizon_);
  z.segment(theta_offset(), np_) = theta;
  for (int t = 0; t < horizon_; ++t) {
    const int ng = problem_.num_path_constraints(t);
    if (ng == 0) continue;
    auto g = constraint_value_.head(ng);
    problem_.path_constraint(t)->Evaluate(X.col(t), U.col(t), theta, g);
    z.segment(slack_offset(t), ng) = g.cwiseMin(0.0);
  }
  if (const ConstraintModel* h = problem_.terminal_inequality()) {
    auto values = constraint_value_.head(h->nc());
    h->Evaluate(X.col(horizon_), Vector(), theta, values);
    z.segment(slack_offset(horizon_), h->nc()) = values.cwiseMin(0.0);
  }
  return z;
}

void TranscriptionForm::Unpack(const ConstVectorRef& z, Matrix& X, Matrix& U, Vector& theta) const {
  X.resize(nx_, horizon_ + 1);
  U.resize(nu_, horizon_);
  for (int t = 0; t < horizon_; ++t) {
    X.col(t) = z.segment(state_offset(t), nx_);
    U.col(t) = z.segment(control_offset(t), nu_);
  }
  X.col(horizon_) = z.segment(state_offset(horizon_), nx_);
  theta = z.segment(theta_offset(), np_);
}

bool TranscriptionForm::InitialGuess(const Matrix& U, const ConstVectorRef& theta, const Matrix& X, Vector& z) const {
  if (X.size() == 0) return InitialGuess(U, theta, z);
  if (X.rows() != nx_ || X.cols() != horizon_ + 1 || !X.allFinite()) return false;
  Matrix states = X;
  problem_.InitialState(theta, states.col(0));
  z = Pack(states, U, theta);
  return true;
}

bool TranscriptionForm::InitialGuess(const Matrix& U, const ConstVectorRef& theta, Vector& z) const {
  Matrix X;
  if (!ShootingForm(problem_).Rollout(U, theta, X)) return false;
  z = Pack(X, U, theta);
  return true;
}

double TranscriptionForm::Objective(const double* z) const {
  const auto theta = Theta(z);
  double f = 0.0;
  for (int t = 0; t < horizon_; ++t) f += problem_.stage_cost(t).Evaluate(StateAt(z, t), ControlAt(z, t), theta);
  return f + problem_.terminal_cost().Evaluate(StateAt(z, horizon_), Vector(), theta);
}

void TranscriptionForm::ObjectiveGradient(const double* z, double* gradient) const {
  Eigen::Map<Vector> grad(gradient, n_);
  grad.setZero();
  const auto theta = Theta(z);
  const int nxu = nx_ + nu_;
  for (int t = 0; t < horizon_; ++t) {
    problem_.stage_cost(t).Gradient(StateAt(z, t), ControlAt(z, t), theta, g_);
    grad.segment(state_offset(t), nxu) += g_.head(nxu);
    grad.segment(theta_offset(), np_) += g_.tail(np_);
  }
  auto g_terminal = g_.head(nx_ + np_);
  problem_.terminal_cost().Gradient(StateAt(z, horizon_), Vector(), theta, g_terminal);
  grad.segment(state_offset(horizon_), nx_) += g_terminal.head(nx_);
  grad.segment(theta_offset(), np_) += g_terminal.tail(np_);
}

void TranscriptionForm::Constraints(const double* z, double* c) const {
  Eigen::Map<Vector> con(c, m_);
  const auto theta = Theta(z);
  problem_.InitialState(theta, f_);
  con.head(nx_) = StateAt(z, 0) - f_;
  for (int t = 0; t < horizon_; ++t) {
    problem_.dynamics(t).Evaluate(StateAt(z, t), ControlAt(z, t), theta, f_);
    con.segment((t + 1) * nx_, nx_) = StateAt(z, t + 1) - f_;
  }
  if (nc_ > 0) {
    auto c_T = con.segment((horizon_ + 1) * nx_, nc_);
    problem_.terminal_constraint().Evaluate(StateAt(z, horizon_), Vector(), theta, c_T);
  }
  for (int t = 0; t < horizon_; ++t) {
    const int ng = problem_.num_path_constraints(t);
    if (ng == 0) continue;
    auto g = con.segment(path_row_offset(t), ng);
    problem_.path_constraint(t)->Evaluate(StateAt(z, t), ControlAt(z, t), theta, g);
    g -= Eigen::Map<const Vector>(z + slack_offset(t), ng);
  }
  if (const ConstraintModel* h = problem_.terminal_inequality()) {
    auto rows = con.segment(path_row_offset(horizon_), h->nc());
    h->Evaluate(StateAt(z, horizon_), Vector(), theta, rows);
    rows -= Eigen::Map<const Vector>(z + slack_offset(horizon_), h->nc());
  }
}

void TranscriptionForm::JacobianValues(const double* z, double* values) const {
  const auto theta = Theta(z);
  const int nxu = nx_ + nu_;
  int k = 0;
  const bool parametric = problem_.has_parametric_initial_state();
  if (parametric) problem_.initial_state_model().Jacobian(theta, f_, X0_jac_);
  for (int i = 0; i < nx_; ++i) {
    values[k++] = 1.0;
    if (parametric)
      for (int j = 0; j < np_; ++j) values[k++] = -X0_jac_(i, j);
  }
  for (int t = 0; t < horizon_; ++t) {
    problem_.dynamics(t).Jacobian(StateAt(z, t), ControlAt(z, t), theta, f_, J_);
    for (int i = 0; i < nx_; ++i) {
      for (int j = 0; j < nxu; ++j) values[k++] = -J_(i, j);
      values[k++] = 1.0;
      for (int j = 0; j < np_; ++j) values[k++] = -J_(i, nxu + j);
    }
  }
  if (nc_ > 0) {
    auto c = constraint_value_.head(nc_);
    auto jac = constraint_jacobian_.topLeftCorner(nc_, nx_ + np_);
    problem_.terminal_constraint().Jacobian(StateAt(z, horizon_), Vector(), theta, c, jac);
    for (int i = 0; i < nc_; ++i)
      for (int j = 0; j < nx_ + np_; ++j) values[k++] = jac(i, j);
  }
  for (int t = 0; t < horizon_; ++t) {
    const int ng = problem_.num_path_constraints(t);
    if (ng == 0) continue;
    auto g = constraint_value_.head(ng);
    auto jac = constraint_jacobian_.topRows(ng);
    problem_.path_constraint(t)->Jacobian(StateAt(z, t), ControlAt(z, t), theta, g, jac);
    for (int i = 0; i < ng; ++i) {
      for (int j = 0; j < nxu + np_; ++j) values[k++] = jac(i, j);
      values[k++] = -1.0;
    }
  }
  if (const ConstraintModel* h = problem_.terminal_inequality()) {
    const int nh = h->nc();
    auto value = constraint_value_.head(nh);
    auto jac = constraint_jacobian_.topLeftCorner(nh, nx_ + np_);
    h->Jacobian(StateAt(z, horizon_), Vector(), theta, value, jac);
    for (int i = 0; i < nh; ++i) {
      for (int j = 0; j < nx_ + np_; ++j) values[k++] = jac(i, j);
      values[k++] = -1.0;
    }
  }
}

void TranscriptionForm::HessianValues(const double* z, double sigma, const double* lambda, double* values) const {
  const auto theta = Theta(z);
  const int nxu = nx_ + nu_;
  theta_hessian_.setZero();
  auto accumulate_theta = [&](const Matrix& H, int offset) {
    int k = 0;
    for (int i = 0; i < np_; ++i)
      for (int j = 0; j <= i; ++j) theta_hessian_[k++] += H(offset + i, offset + j);
  };
  // Stage blocks: σ∇²ℓ_t - Σ_i λ_{t+1,i} ∇²F_t,i  (c_{t+1} = x_{t+1} - F_t) + Σ_i λ_g,i ∇²g_t,i.
  int k = 0;
  const int theta_rows_start = horizon_ * nxu * (nxu + 1) / 2 + nx_ * (nx_ + 1) / 2;
  int kt = theta_rows_start;  // θ rows against stage variables, in pattern order
  for (int t = 0; t < horizon_; ++t) {
    const auto x = StateAt(z, t);
    const auto u = ControlAt(z, t);
    lambda_ = -Eigen::Map<const Vector>(lambda + (t + 1) * nx_, nx_);
    if (problem_.dynamics(t).HasSecondDerivatives()) {
      problem_.dynamics(t).WeightedHessian(x, u, theta, lambda_, H_);
    } else {
      H_.setZero();  // Gauss-Newton on this stage
    }
    problem_.stage_cost(t).GradientAndHessian(x, u, theta, g_, H_cost_);
    H_ += sigma * H_cost_;
    if (const int ng = problem_.num_path_constraints(t); ng > 0) {
      constraint_lambda_.head(ng) = Eigen::Map<const Vector>(lambda + path_row_offset(t), ng);
      problem_.path_constraint(t)->WeightedHessian(x, u, theta, constraint_lambda_.head(ng), constraint_hessian_);
      H_ += constraint_hessian_;
    }
    for (int a = 0; a < nxu; ++a)
      for (int b = 0; b <= a; ++b) values[k++] = H_(a, b);
    for (int i = 0; i < np_; ++i)
      for (int a = 0; a < nxu; ++a) values[kt++] = H_(nxu + i, a);
    accumulate_theta(H_, nxu);
  }
  // Terminal: σ∇²Φ over (x_T, θ).
  auto g_terminal = g_.head(nx_ + np_);
  auto H_terminal = H_cost_.topLeftCorner(nx_ + np_, nx_ + np_);
  problem_.terminal_cost().GradientAndHessian(StateAt(z, horizon_), Vector(), theta, g_terminal, H_terminal);
  H_.topLeftCorner(nx_ + np_, nx_ + np_) = sigma * H_terminal;
  if (nc_ > 0) {  // + Σ λ_c,i ∇²c_T,i over (x_T, θ)
    constraint_lambda_.head(nc_) = Eigen::Map<const Vector>(lambda + (horizon_ + 1) * nx_, nc_);
    problem_.terminal_constraint().WeightedHessian(StateAt(z, horizon_), Vector(), theta, constraint_lambda_.head(nc_),
                                                   H_terminal);
    H_.topLeftCorner(nx_ + np_, nx_ + np_) += H_terminal;
  }
  if (const ConstraintModel* h = problem_.terminal_inequality()) {  // + Σ λ_h,i ∇²h_i over (x_T, θ)
    const int nh = h->nc();
    constraint_lambda_.head(nh) = Eigen::Map<const Vector>(lambda + path_row_offset(horizon_), nh);
    h->WeightedHessian(StateAt(z, horizon_), Vector(), theta, constraint_lambda_.head(nh), H_terminal);
    H_.topLeftCorner(nx_ + np_, nx_ + np_) += H_terminal;
  }
  for (int a = 0; a < nx_; ++a)
    for (int b = 0; b <= a; ++b) values[k++] = H_(a, b);
  for (int i = 0; i < np_; ++i)
    for (int a = 0; a < nx_; ++a) values[kt++] = H_(nx_ + i, a);
  accumulate_theta(H_, nx_);
  // c_0 = x_0 - x_0(θ): -Σ λ_0,i ∇²x_0,i(θ).
  if (problem_.has_parametric_initial_state()) {
    lambda_ = -Eigen::Map<const Vector>(lambda, nx_);
    problem_.initial_state_model().WeightedHessian(theta, lambda_, X0_hess_);
    int kk = 0;
    for (int i = 0; i < np_; ++i)
      for (int j = 0; j <= i; ++j) theta_hessian_[kk++] += X0_hess_(i, j);
  }
  for (int i = 0; i < theta_hessian_.size(); ++i) values[kt++] = theta_hessian_[i];
}

double TranscriptionForm::MaxDefect(const double* z) const {
  Vector c(m_);
  Constraints(z, c.data());
  return c.cwiseAbs().maxCoeff();
}

std::string TranscriptionForm::DescribeVariable(int i) const {
  auto quoted = [](const std::string& name) { return "'" + name + "'"; };
  if (i < 0 || i >= n_) return "variable " + std::to_string(i) + " (out of range)";
  if (i < theta_offset()) {
    const int t = i / (nx_ + nu_), k = i % (nx_ + nu_);
    if (k < nx_) return "state " + quoted(problem_.state_name(k)) + " at stage " + std::to_string(t);
    return "control " + quoted(problem_.control_name(k - nx_)) + " at stage " + std::to_string(t);
  }
  if (i < theta_offset() + np_) return "theta " + quoted(problem_.parameter_name(i - theta_offset()));
  const int s = i - theta_offset() - np_;
  for (int t = 0; t <= horizon_; ++t)
    if (s < path_start_[t + 1])
      return t < horizon_ ? "slack of path inequality " + std::to_string(s - path_start_[t]) + " at stage " + std::to_string(t)
                          : "slack of terminal inequality " + std::to_string(s - path_start_[t]);
  return "variable " + std::to_string(i);
}

std::string TranscriptionForm::DescribeConstraint(int j) const {
  if (j < 0 || j >= m_) return "constraint " + std::to_string(j) + " (out of range)";
  if (j < nx_) return "initial state '" + problem_.state_name(j) + "'";
  if (j < (horizon_ + 1) * nx_)
    return "defect of '" + problem_.state_name(j % nx_) + "' at stage " + std::to_string(j / nx_);
  if (j < (horizon_ + 1) * nx_ + nc_) return "terminal constraint " + std::to_string(j - (horizon_ + 1) * nx_);
  const int s = j - (horizon_ + 1) * nx_ - nc_;
  for (int t = 0; t <= horizon_; ++t)
    if (s < path_start_[t + 1])
      return t < horizon_ ? "path inequality " + std::to_string(s - path_start_[t]) + " at stage " + std::to_string(t)
                          : "terminal inequality " + std::to_string(s - path_start_[t]);
  return "constraint " + std::to_string(j);
}

}  // namespace ocp
