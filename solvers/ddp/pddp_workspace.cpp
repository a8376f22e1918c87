#include "pddp_workspace.h"

#include "backward_pass_fixed.h"

#include <cmath>
#include <limits>

namespace ocp::pddp {

Workspace::Workspace(const Problem& p, int parameters_optimised, bool second_order_in)
    : second_order(second_order_in), nx(p.nx()), nu(p.nu()), np(p.np()), npo(parameters_optimised),
      nd(nx + nu + npo), T(p.horizon()),
      theta_llt(parameters_optimised) {  // built in place: copying a never-computed LLT reads its info
  const int nzo = nd, ny = nx + npo;
  X.resize(nx, T + 1);
  X_trial.resize(nx, T + 1);
  U.resize(nu, T);
  U_trial.resize(nu, T);
  theta.resize(np);
  theta_trial.resize(np);
  if (second_order) {  // the comparison with the Gauss-Newton step keeps the full step's trial point
    X_alternative.resize(nx, T + 1);
    U_alternative.resize(nu, T);
    theta_alternative.resize(np);
  }
  jac.assign(T, Matrix(nx, nd));
  gaps = Matrix::Zero(nx, T);
  dX.resize(nx, T + 1);
  dU.resize(nu, T);
  cost_grad.assign(T, Vector(nd));
  cost_hess.assign(T, Matrix(nd, nd));
  cost_hess_fixed.assign(T, 0);
  terminal_grad.resize(ny);
  terminal_hess.resize(ny, ny);
  if (second_order) dyn_hess.resize(nd, nd);
  dyn_theta_columns.resize(nd, npo);
  k.assign(T, Vector::Zero(nu));
  K.assign(T, Matrix::Zero(nu, nx));
  M.assign(T, Matrix::Zero(nu, npo));
  m = Vector::Zero(npo);
  grad_U.resize(nu, T);
  grad_theta.resize(np);
  policy_grad_U.resize(nu, T);
  policy_grad_theta.resize(np);
  policy_costate.resize(nx);
  free_gradient.resize(nu);
  f.resize(nx);
  Vy.resize(ny);
  Qz.resize(nzo);
  Qy.resize(ny);
  u_lower.resize(nu);
  u_upper.resize(nu);
  theta_lower.resize(npo);
  theta_upper.resize(npo);
  dx.resize(nx);
  dtheta.resize(npo);
  W_theta.resize(npo);
  Vyy.resize(ny, ny);
  Vyy_sym.resize(ny, ny);
  Qzz.resize(nzo, nzo);
  P.resize(nx, std::max(nzo, npo));
  Quu_reg.resize(nu, nu);
  Qyy.resize(ny, ny);
  Quy.resize(nu, ny);
  Ky.resize(nu, ny);
  QuuKy.resize(nu, ny);
  W_thetatheta.resize(npo, npo);
  theta_reg.resize(npo, npo);
  x0_jac.resize(nx, np);
  x0_hess.resize(np, np);
  rhs.resize(nu, ny);
  Quu_k.resize(nu);
  active = Matrix::Zero(nu, T);
  active_proposed = Matrix::Zero(nu, T);
  control_multiplier.resize(nu);
  stage_Qu.assign(T, Vector::Zero(nu));
  stage_Quu.assign(T, Matrix::Zero(nu, nu));
  stage_Quy.assign(T, Matrix::Zero(nu, ny));
  if (second_order) stage_dyn_hess.assign(T, Matrix::Zero(nd, nd));
}

namespace {
// ∇ℓ (and ∇²ℓ unless it is constant and already known) over z, or over (x, u) with θ fixed.
void CostDerivatives(const CostModel& cost, bool with_theta, const ConstVectorRef& x, const ConstVectorRef& u,
                     const ConstVectorRef& theta, VectorRef gradient, MatrixRef hessian, char& hessian_known) {
  if (hessian_known) {
    if (with_theta) {
      cost.Gradient(x, u, theta, gradient);
    } else {
      cost.GradientWrtStateControl(x, u, theta, gradient);
    }
    return;
  }
  if (with_theta) {
    cost.GradientAndHessian(x, u, theta, gradient, hessian);
  } else {
    cost.GradientAndHessianWrtStateControl(x, u, theta, gradient, hessian);
  }
  hessian_known = cost.HasConstantHessian();
}
}  // namespace

void EvaluateDerivatives(const Problem& p, Workspace& w, StagePool* pool) {
  const bool with_theta = w.npo > 0;  // θ optimised: differentiate it too
  auto stages = [&](int begin, int end) {
    thread_local Vector next;  // F's value, per thread (sized once per thread and nx)
    next.resize(w.nx);
    for (int t = begin; t < end; ++t) {
      const auto x = w.X.col(t), u = w.U.col(t);
      if (with_theta) {
        p.dynamics(t).Jacobian(x, u, w.theta, next, w.jac[t]);
      } else {
        p.dynamics(t).JacobianWrtStateControl(x, u, w.theta, next, w.jac[t]);
      }
      if (w.multiple_shooting) w.gaps.col(t) = next - w.X.col(t + 1);
      CostDerivatives(p.stage_cost(t), with_theta, x, u, w.theta, w.cost_grad[t], w.cost_hess[t], w.cost_hess_fixed[t]);
    }
  };
  if (pool != nullptr) {
    pool->Run(w.T, stages);
  } else {
    stages(0, w.T);
  }
  CostDerivatives(p.terminal_cost(), with_theta, w.X.col(w.T), Vector(), w.theta, w.terminal_grad, w.terminal_hess,
                  w.terminal_hess_fixed);
}

void ReducedGradient(const Problem& p, Workspace& w) {
  if (w.fixed_size_kernels && FixedSizeReducedGradient(p, w)) return;
  const int nx = w.nx, nu = w.nu, npo = w.npo;
  // Two gradients of J, each zero exactly where the other is (the change of variables between
  // them is unit triangular):
  //  - open loop, ∇_U J and ∇_θ J: λ_T = Φ_x, λ_t = ℓ_x + F_xᵀ λ_{t+1}, ∇_{u_t} J = ℓ_u + F_uᵀ λ_{t+1},
  //    ∇_θ J = Φ_θ + Σ_t (ℓ_θ + F_θᵀ λ_{t+1}) (+ ∂x_0/∂θᵀ λ_0);
  //  - in the coordinates u_t = v_t + K̃_t δx_t + M̃_t δθ of the last backward pass's gains (K̃, M̃:
  //    K, M without the rows of controls at a bound), g_t = ∂J/∂v_t = ℓ_u + F_uᵀ π_{t+1} with
  //    π_t = ℓ_x + F_xᵀ π_{t+1} + K̃_tᵀ g_t, and ∂J/∂θ adds M̃_tᵀ g_t per stage.
  // λ runs backward through F_xᵀ alone and, where the rollout is unstable, grows round-off with
  // it; π runs through the closed loop. (Measured at points the KKT check verifies to 1e-9 or
  // better: the acrobot with θ free, 26 open loop against 8e-13; cartpole_long at T = 800, 20 —
  // the control box — against 3e-19.) λ is kept in Vy.head(nx), free before the backward pass.
  auto lambda = w.Vy.head(nx);
  lambda = w.terminal_grad.head(nx);
  w.policy_costate = lambda;
  w.grad_theta.setZero();
  w.grad_theta.head(npo) = w.terminal_grad.tail(npo);
  w.policy_grad_theta = w.grad_theta;
  for (int t = w.T - 1; t >= 0; --t) {
    const auto Fx = w.jac[t].leftCols(nx), Fu = w.jac[t].middleCols(nx, nu), Ftheta = w.jac[t].rightCols(npo);
    const auto lx = w.cost_grad[t].head(nx), lu = w.cost_grad[t].segment(nx, nu), ltheta = w.cost_grad[t].tail(npo);
    w.grad_U.col(t) = lu;
    w.grad_U.col(t).noalias() += Fu.transpose() * lambda;
    auto g = w.policy_grad_U.col(t);
    g = lu;
    g.noalias() += Fu.transpose() * w.policy_costate;
    if (npo > 0) {
      w.grad_theta.head(npo) += ltheta;
      w.grad_theta.head(npo).noalias() += Ftheta.transpose() * lambda;
      w.policy_grad_theta.head(npo) += ltheta;
      w.policy_grad_theta.head(npo).noalias() += Ftheta.transpose() * w.policy_costate;
    }
    w.dx.noalias() = Fx.transpose() * lambda;
    lambda = lx + w.dx;
    const Bounds& b = p.control_bounds(t);
    for (int i = 0; i < nu; ++i) {
      const double u = w.U(i, t);
      w.free_gradient[i] = (u <= b.lower[i] || u >= b.upper[i]) ? 0.0 : g[i];
    }
    w.dx.noalias() = Fx.transpose() * w.policy_costate;
    w.policy_costate = lx + w.dx;
    w.policy_costate.noalias() += w.K[t].transpose() * w.free_gradient;
    if (npo > 0) w.policy_grad_theta.head(npo).noalias() += w.M[t].transpose() * w.free_gradient;
  }
  if (npo > 0 && p.has_parametric_initial_state()) {
    p.initial_state_model().Jacobian(w.theta, w.f, w.x0_jac);
    w.grad_theta.noalias() += w.x0_jac.transpose() * lambda;
    w.policy_grad_theta.noalias() += w.x0_jac.transpose() * w.policy_costate;
  }
}

namespace {

// Q expansion at stage t from V' = (Vy, Vyy) (see pddp_solver.h), then its blocks over
// y = (x, θ) and u.
void ExpandQ(const Problem& p, int t, Workspace& w) {
  const int nx = w.nx, nu = w.nu, npo = w.npo, nzo = w.nd;
  const Matrix& Fz = w.jac[t];
  w.Qz = w.cost_grad[t].head(nzo);
  w.Qz.noalias() += Fz.transpose() * w.Vy.head(nx);
  w.Qz.tail(npo) += w.Vy.tail(npo);
  w.P.leftCols(nzo).noalias() = w.Vyy.topLeftCorner(nx, nx) * Fz;
  w.Qzz = w.cost_hess[t].topLeftCorner(nzo, nzo);
  w.Qzz.noalias() += Fz.transpose() * w.P.leftCols(nzo);
  if (npo > 0) {
    w.Qzz.rightCols(npo).noalias() += Fz.transpose() * w.Vyy.topRightCorner(nx, npo);
    w.Qzz.bottomRows(npo).noalias() += w.Vyy.bottomLeftCorner(npo, nx) * Fz;
    w.Qzz.bottomRightCorner(npo, npo) += w.Vyy.bottomRightCorner(npo, npo);
  }
  if (w.second_order && w.contract_dynamics_hessians && w.reuse_dynamics_hessians) {
    w.Qzz += w.stage_dyn_hess[t];  // the first pass's (see Workspace::stage_dyn_hess)
  } else if (w.second_order && w.contract_dynamics_hessians) {  // V'_x·F_zz = Σ_i V'_x,i ∇²F_i, now that V'_x is known
    const auto x = w.X.col(t), u = w.U.col(t);
    const auto lambda = w.Vy.head(nx);
    if (npo > 0) {
      p.dynamics(t).WeightedHessian(x, u, w.theta, lambda, w.dyn_hess);
    } else {
      p.dynamics(t).WeightedHessianWrtStateControl(x, u, w.theta, lambda, w.dyn_hess);
    }
    if (w.store_q && !w.use_active_set) w.stage_dyn_hess[t] = w.dyn_hess;
    w.Qzz += w.dyn_hess;
  } else if (w.theta_curvature && npo > 0) {  // its θ columns and rows alone (Workspace::theta_curvature)
    p.dynamics(t).WeightedHessianParameterColumns(w.X.col(t), w.U.col(t), w.theta, w.Vy.head(nx), w.dyn_theta_columns);
    w.Qzz.rightCols(npo) += w.dyn_theta_columns;
    w.Qzz.bottomLeftCorner(npo, nx + nu) += w.dyn_theta_columns.topRows(nx + nu).transpose();
  }
  w.Qy.head(nx) = w.Qz.head(nx);
  w.Qy.tail(npo) = w.Qz.tail(npo);
  w.Qyy.topLeftCorner(nx, nx) = w.Qzz.topLeftCorner(nx, nx);
  w.Qyy.topRightCorner(nx, npo) = w.Qzz.topRightCorner(nx, npo);
  w.Qyy.bottomLeftCorner(npo, nx) = w.Qzz.bottomLeftCorner(npo, nx);
  w.Qyy.bottomRightCorner(npo, npo) = w.Qzz.bottomRightCorner(npo, npo);
  w.Quy.leftCols(nx) = w.Qzz.block(nx, 0, nu, nx);
  w.Quy.rightCols(npo) = w.Qzz.block(nx, nx + nu, nu, npo);
}

}  // namespace

bool ComputeGains(const Problem& p, int t, double mu, Workspace& w) {
  const int nx = w.nx, nu = w.nu;
  const auto Quu = w.Qzz.block(nx, nx, nu, nu);
  const auto Qu = w.Qz.segment(nx, nu);
  w.Quu_reg = Quu;
  w.Quu_reg.diagonal().array() += mu;
  const Bounds& b = p.control_bounds(t);
  w.u_lower = b.lower - w.U.col(t);
  w.u_upper = b.upper - w.U.col(t);
  if (w.use_active_set) HoldActiveRows(w.active.col(t), w.u_lower, w.u_upper);
  if (w.store_q) {
    w.stage_Qu[t] = Qu;
    w.stage_Quu[t] = Quu;
    w.stage_Quy[t] = w.Quy;
  }
  if (!w.control_qp.Solve(w.Quu_reg, w.Qz.segment(nx, nu), w.u_lower, w.u_upper, w.k[t])) return false;
  const auto& free = w.control_qp.free_indices();
  // Column by column: Eigen's triangular solve with a matrix right-hand side allocates its
  // blocking workspace, the vector one does not.
  const auto& llt = w.control_qp.free_factor();
  if (w.control_qp.all_free()) {
    w.Ky = -w.Quy;
    for (int j = 0; j < w.Ky.cols(); ++j) {
      auto column = w.Ky.col(j);
      llt.solveInPlace(column);
    }
  } else {
    w.Ky.setZero();
    const int nf = static_cast<int>(free.size());
    for (int j = 0; j < w.Ky.cols() && nf > 0; ++j) {
      auto column = w.rhs.col(j).head(nf);
      for (int i = 0; i < nf; ++i) column[i] = -w.Quy(free[i], j);
      llt.solveInPlace(column);
      for (int i = 0; i < nf; ++i) w.Ky(free[i], j) = column[i];
    }
  }
  w.K[t] = w.Ky.leftCols(nx);
  w.M[t] = w.Ky.rightCols(w.npo);
  w.expected_linear += w.k[t].dot(Qu);
  w.Quu_k.noalias() = Quu * w.k[t];
  w.expected_quadratic += 0.5 * w.k[t].dot(w.Quu_k);
  return true;
}

namespace {

// V_y = Q_y + K_yᵀ Q_uu k + K_yᵀ Q_u + Q_yu k,  V_yy = Q_yy + K_yᵀ Q_uu K_y + K_yᵀ Q_uy + Q_yu K_y.
void UpdateValue(int t, Workspace& w) {
  const int nx = w.nx, nu = w.nu;
  const auto Quu = w.Qzz.block(nx, nx, nu, nu);
  const auto Qu = w.Qz.segment(nx, nu);
  w.QuuKy.noalias() = Quu * w.Ky;
  w.Vy = w.Qy;
  w.Vy.noalias() += w.QuuKy.transpose() * w.k[t];
  w.Vy.noalias() += w.Ky.transpose() * Qu;
  w.Vy.noalias() += w.Quy.transpose() * w.k[t];
  w.Vyy_sym = w.Qyy;
  w.Vyy_sym.noalias() += w.Ky.transpose() * w.QuuKy;
  w.Vyy_sym.noalias() += w.Ky.transpose() * w.Quy;
  w.Vyy_sym.noalias() += w.Quy.transpose() * w.Ky;
  w.Vyy = 0.5 * (w.Vyy_sym + w.Vyy_sym.transpose());
}

}  // namespace

bool ParameterStep(const Problem& p, double mu, Workspace& w) {
  const int nx = w.nx, npo = w.npo;
  w.W_theta = w.Vy.tail(npo);
  w.W_thetatheta = w.Vyy.bottomRightCorner(npo, npo);
  if (p.has_parametric_initial_state()) {
    p.initial_state_model().Jacobian(w.theta, w.f, w.x0_jac);
    const auto X0p = w.x0_jac.leftCols(npo);
    w.W_theta.noalias() += X0p.transpose() * w.Vy.head(nx);
    w.P.leftCols(npo).noalias() = w.Vyy.topLeftCorner(nx, nx) * X0p;
    w.W_thetatheta.noalias() += X0p.transpose() * w.P.leftCols(npo);
    w.W_thetatheta.noalias() += X0p.transpose() * w.Vyy.topRightCorner(nx, npo);
    w.W_thetatheta.noalias() += w.Vyy.bottomLeftCorner(npo, nx) * X0p;
    if ((w.second_order && w.contract_dynamics_hessians) || w.theta_curvature) {
      p.initial_state_model().WeightedHessian(w.theta, w.Vy.head(nx), w.x0_hess);
      w.W_thetatheta += w.x0_hess.topLeftCorner(npo, npo);
    }
  }
  w.theta_lower = p.theta_bounds().lower.head(npo) - w.theta.head(npo);
  w.theta_upper = p.theta_bounds().upper.head(npo) - w.theta.head(npo);
  // W_θθ depends on no control gain, so an indefinite W_θθ is regularised here, by its own μ_θ
  // (from μ, ×10 per failure, starting at 1e-8 of W_θθ's largest entry), without repeating
  // the backward pass.
  const double floor = 1e-8 * (1.0 + w.W_thetatheta.cwiseAbs().maxCoeff());
  w.theta_regularization = mu;
  for (int attempt = 0;; ++attempt) {
    w.theta_reg = w.W_thetatheta;
    w.theta_reg.diagonal().array() += w.theta_regularization;
    // With theta_curvature, convex on all of θ, not only on the QP's free set: where controls
    // have no cost of their own the Gauss-Newton Q_uu is nearly singular, and the Schur term
    // −Q_θu Q_uu⁻¹ Q_uθ of the kept curvature reached −1e13 (brachistochrone_constrained, GN-AL);
    // the box QP then returned the far bound, the vertex of a nonconvex model, whose predicted
    // decrease no step had (a numerical failure after 11 iterations). Without it a bound may
    // hold a direction of negative curvature (tried on all of θ for full PDDP: the θ-free
    // quadrotor, its inertias on their bounds, went from converged to its iteration limit).
    bool convex = true;
    if (w.theta_curvature) {
      w.theta_llt.compute(w.theta_reg);
      convex = w.theta_llt.info() == Eigen::Success;
    }
    if (convex && w.theta_qp.Solve(w.theta_reg, w.W_theta, w.theta_lower, w.theta_upper, w.m)) break;
    if (attempt == 40) return false;
    w.theta_regularization = std::max(10.0 * w.theta_regularization, floor);
  }
  w.expected_linear += w.m.dot(w.W_theta);
  w.dtheta.noalias() = w.W_thetatheta * w.m;
  w.expected_quadratic += 0.5 * w.m.dot(w.dtheta);
  return true;
}

bool BackwardPass(const Problem& p, double mu, Workspace& w) {
  if (w.fixed_size_kernels) {
    bool completed = false;
    if (FixedSizeBackwardPass(p, mu, w, &completed)) return completed;
  }
  const int nx = w.nx, npo = w.npo;
  w.expected_linear = w.expected_quadratic = 0.0;
  // V_T over y = (x, θ_optimised): Φ's gradient and Hessian.
  w.Vy.head(nx) = w.terminal_grad.head(nx);
  w.Vy.tail(npo) = w.terminal_grad.segment(nx, npo);
  w.Vyy.topLeftCorner(nx, nx) = w.terminal_hess.topLeftCorner(nx, nx);
  w.Vyy.topRightCorner(nx, npo) = w.terminal_hess.block(0, nx, nx, npo);
  w.Vyy.bottomLeftCorner(npo, nx) = w.terminal_hess.block(nx, 0, npo, nx);
  w.Vyy.bottomRightCorner(npo, npo) = w.terminal_hess.block(nx, nx, npo, npo);
  for (int t = w.T - 1; t >= 0; --t) {
    if (w.multiple_shooting) {  // V' around F(x_t, u_t, θ) = x_{t+1} + d_t
      w.Vy.noalias() += w.Vyy.leftCols(nx) * w.gaps.col(t);
    }
    ExpandQ(p, t, w);
    if (!ComputeGains(p, t, mu, w)) return false;
    UpdateValue(t, w);
  }
  return npo == 0 || ParameterStep(p, mu, w);
}

double ForwardPass(const Problem& p, double step, Workspace& w) {
  const int npo = w.npo, T = w.T;
  w.theta_trial = w.theta;
  w.theta_trial.head(npo) += step * w.m;
  w.theta_trial = w.theta_trial.cwiseMax(p.theta_bounds().lower).cwiseMin(p.theta_bounds().upper);
  w.dtheta = w.theta_trial.head(npo) - w.theta.head(npo);
  p.InitialState(w.theta_trial, w.X_trial.col(0));
  if (!w.X_trial.col(0).allFinite()) return std::numeric_limits<double>::infinity();
  double cost = 0.0;
  for (int t = 0; t < T; ++t) {
    w.dx = w.X_trial.col(t) - w.X.col(t);
    auto u = w.U_trial.col(t);
    u = w.U.col(t) + step * w.k[t];
    u.noalias() += w.K[t] * w.dx;
    u.noalias() += w.M[t] * w.dtheta;
    const Bounds& b = p.control_bounds(t);
    u = u.cwiseMax(b.lower).cwiseMin(b.upper);
    cost += p.stage_cost(t).Evaluate(w.X_trial.col(t), u, w.theta_trial);
    p.dynamics(t).Evaluate(w.X_trial.col(t), u, w.theta_trial, w.X_trial.col(t + 1));
    if (!w.X_trial.col(t + 1).allFinite()) return std::numeric_limits<double>::infinity();
  }
  cost += p.terminal_cost().Evaluate(w.X_trial.col(T), Vector(), w.theta_trial);
  return std::isfinite(cost) ? cost : std::numeric_limits<double>::infinity();
}

namespace {
// The linear step's start, shared by LinearStep and RefineActiveSet: δθ = m within the bounds and
// δx_0 = ∂x_0/∂θ δθ.
void StartLinearStep(const Problem& p, Workspace& w) {
  const int npo = w.npo;
  w.dtheta = w.theta.head(npo) + w.m;
  w.dtheta = w.dtheta.cwiseMax(p.theta_bounds().lower.head(npo)).cwiseMin(p.theta_bounds().upper.head(npo)) -
             w.theta.head(npo);
  w.dX.col(0).setZero();
  if (npo > 0 && p.has_parametric_initial_state()) {
    p.initial_state_model().Jacobian(w.theta, w.f, w.x0_jac);
    w.dX.col(0).noalias() = w.x0_jac.leftCols(npo) * w.dtheta;
  }
}

// δx_{t+1} = F_z δz_t + d_t on the stored Jacobian, from w.dX.col(t), w.dU.col(t), w.dtheta
// (d_t = 0 in single shooting).
void PropagateLinearState(int t, Workspace& w) {
  const int nx = w.nx, nu = w.nu, npo = w.npo;
  const Matrix& Fz = w.jac[t];
  auto next = w.dX.col(t + 1);
  next = w.gaps.col(t);
  next.noalias() += Fz.leftCols(nx) * w.dX.col(t);
  next.noalias() += Fz.middleCols(nx, nu) * w.dU.col(t);
  if (npo > 0) next.noalias() += Fz.rightCols(npo) * w.dtheta;
}
}  // namespace

double LinearStep(const Problem& p, Workspace& w) {
  const int nx = w.nx, nu = w.nu, npo = w.npo, T = w.T;
  StartLinearStep(p, w);
  double derivative = 0.0;
  for (int t = 0; t < T; ++t) {
    auto du = w.dU.col(t);
    du = w.k[t];
    du.noalias() += w.K[t] * w.dX.col(t);
    du.noalias() += w.M[t] * w.dtheta;
    const Bounds& b = p.control_bounds(t);
    du = (w.U.col(t) + du).cwiseMax(b.lower).cwiseMin(b.upper) - w.U.col(t);
    PropagateLinearState(t, w);
    const Vector& g = w.cost_grad[t];
    derivative += g.head(nx).dot(w.dX.col(t)) + g.segment(nx, nu).dot(du);
    if (npo > 0) derivative += g.tail(npo).dot(w.dtheta);
  }
  derivative += w.terminal_grad.head(nx).dot(w.dX.col(T));
  if (npo > 0) derivative += w.terminal_grad.tail(npo).dot(w.dtheta);
  return derivative;
}

int RefineActiveSet(const Problem& p, double mu, bool from_gains, Workspace& w) {
  const int nx = w.nx, nu = w.nu, npo = w.npo, T = w.T;
  StartLinearStep(p, w);
  int infeasible = 0;
  for (int t = 0; t < T; ++t) {
    const Bounds& b = p.control_bounds(t);
    const auto u = w.U.col(t);
    auto active = w.active.col(t);
    if (from_gains) {  // the box QP's clamped rows: its step sits on their bounds (to round-off)
      for (int i = 0; i < nu; ++i) {
        const double ui = u[i] + w.k[t][i], tolerance = 1e-12 * (1.0 + std::abs(u[i]));
        active[i] = ui <= b.lower[i] + tolerance ? -1.0 : ui >= b.upper[i] - tolerance ? 1.0 : 0.0;
      }
    }
    // The step of this set itself (not projected: the complementary solution the pivoting
    // rule is about; held rows sit on their bounds, free ones may leave them).
    auto du = w.dU.col(t);
    du = w.k[t];
    du.noalias() += w.K[t] * w.dX.col(t);
    du.noalias() += w.M[t] * w.dtheta;
    // The multipliers of the held rows: g = Q_u + (Q_uu + μI) δu + Q_uy δy.
    auto& g = w.control_multiplier;
    g = w.stage_Qu[t];
    g.noalias() += w.stage_Quu[t] * du;
    g += mu * du;
    g.noalias() += w.stage_Quy[t].leftCols(nx) * w.dX.col(t);
    if (npo > 0) g.noalias() += w.stage_Quy[t].rightCols(npo) * w.dtheta;
    auto proposed = w.active_proposed.col(t);
    for (int i = 0; i < nu; ++i) {
      const double ui = u[i] + du[i], tolerance = 1e-12 * (1.0 + std::abs(u[i]));
      double next = active[i];
      if (active[i] == 0.0) {
        next = ui < b.lower[i] - tolerance ? -1.0 : ui > b.upper[i] + tolerance ? 1.0 : 0.0;
      } else if ((active[i] < 0.0 && g[i] < 0.0) || (active[i] > 0.0 && g[i] > 0.0)) {
        next = 0.0;  // the cost falls into the box: release the bound
      }
      infeasible += next != active[i];
      proposed[i] = next;
    }
    PropagateLinearState(t, w);
  }
  return infeasible;
}

void ChangeActiveSet(bool block, Workspace& w) {
  if (block) {
    w.active = w.active_proposed;
    return;
  }
  // Murty's single pivot: the last infeasible row in a fixed order (stage-major).
  for (Eigen::Index j = w.active.size() - 1; j >= 0; --j) {
    if (w.active_proposed.data()[j] != w.active.data()[j]) {
      w.active.data()[j] = w.active_proposed.data()[j];
      return;
    }
  }
}

double TrialPoint(const Problem& p, double step, Workspace& w, double* gap_l1) {
  const int npo = w.npo, T = w.T;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  *gap_l1 = kInf;
  w.theta_trial = w.theta;
  w.theta_trial.head(npo) += step * w.m;
  w.theta_trial = w.theta_trial.cwiseMax(p.theta_bounds().lower).cwiseMin(p.theta_bounds().upper);
  w.dtheta = w.theta_trial.head(npo) - w.theta.head(npo);
  p.InitialState(w.theta_trial, w.X_trial.col(0));
  if (!w.X_trial.col(0).allFinite()) return kInf;
  double cost = 0.0;
  for (int t = 0; t < T; ++t) {
    w.dx = w.X_trial.col(t) - w.X.col(t);
    auto u = w.U_trial.col(t);
    u = w.U.col(t) + step * w.k[t];
    u.noalias() += w.K[t] * w.dx;
    u.noalias() += w.M[t] * w.dtheta;
    const Bounds& b = p.control_bounds(t);
    u = u.cwiseMax(b.lower).cwiseMin(b.upper);
    cost += p.stage_cost(t).Evaluate(w.X_trial.col(t), u, w.theta_trial);
    auto next = w.X_trial.col(t + 1);
    p.dynamics(t).Evaluate(w.X_trial.col(t), u, w.theta_trial, next);
    next -= (1.0 - step) * w.gaps.col(t);  // the gap left open: (1 - ε) d_t
    if (!next.allFinite()) return kInf;
  }
  cost += p.terminal_cost().Evaluate(w.X_trial.col(T), Vector(), w.theta_trial);
  if (!std::isfinite(cost)) return kInf;
  *gap_l1 = (1.0 - step) * w.gaps.lpNorm<1>();
  return cost;
}

double LinearTrialPoint(const Problem& p, double step, Workspace& w, double* gap_l1) {
  const int npo = w.npo, T = w.T;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  *gap_l1 = kInf;
  w.theta_trial = w.theta;
  w.theta_trial.head(npo) += step * w.dtheta;
  w.theta_trial = w.theta_trial.cwiseMax(p.theta_bounds().lower).cwiseMin(p.theta_bounds().upper);
  p.InitialState(w.theta_trial, w.X_trial.col(0));
  w.X_trial.rightCols(T) = w.X.rightCols(T) + step * w.dX.rightCols(T);
  double cost = 0.0, gaps = 0.0;
  for (int t = 0; t < T; ++t) {
    auto u = w.U_trial.col(t);
    u = w.U.col(t) + step * w.dU.col(t);
    const Bounds& b = p.control_bounds(t);
    u = u.cwiseMax(b.lower).cwiseMin(b.upper);
    cost += p.stage_cost(t).Evaluate(w.X_trial.col(t), u, w.theta_trial);
    p.dynamics(t).Evaluate(w.X_trial.col(t), u, w.theta_trial, w.f);
    gaps += (w.f - w.X_trial.col(t + 1)).lpNorm<1>();
  }
  cost += p.terminal_cost().Evaluate(w.X_trial.col(T), Vector(), w.theta_trial);
  if (!std::isfinite(cost) || !std::isfinite(gaps) || !w.X_trial.allFinite()) return kInf;
  *gap_l1 = gaps;
  return cost;
}

}  // namespace ocp::pddp
