#include "backward_pass_fixed.h"

#include <Eigen/Cholesky>

#include "box_qp_fixed.h"

namespace ocp::pddp {
namespace {

template <int NX, int NU, int NPO>
bool Run(const Problem& p, double mu, Workspace& w) {
  constexpr int NY = NX + NPO, NZ = NX + NU + NPO;
  using VecU = Eigen::Matrix<double, NU, 1>;
  using VecY = Eigen::Matrix<double, NY, 1>;
  using VecZ = Eigen::Matrix<double, NZ, 1>;
  using MatUU = Eigen::Matrix<double, NU, NU>;
  using MatUY = Eigen::Matrix<double, NU, NY>;
  using MatYY = Eigen::Matrix<double, NY, NY>;
  using MatZZ = Eigen::Matrix<double, NZ, NZ>;
  using MatXZ = Eigen::Matrix<double, NX, NZ>;
  w.expected_linear = w.expected_quadratic = 0.0;
  // V_T over y = (x, θ optimised) = Φ's gradient and Hessian (EvaluateDerivatives sizes them so).
  VecY Vy = Eigen::Map<const VecY>(w.terminal_grad.data());
  MatYY Vyy = Eigen::Map<const MatYY>(w.terminal_hess.data());
  for (int t = w.T - 1; t >= 0; --t) {
    if (w.multiple_shooting) {  // V' around F(x_t, u_t, θ) = x_{t+1} + d_t
      Vy.noalias() += Vyy.template leftCols<NX>() * Eigen::Map<const Eigen::Matrix<double, NX, 1>>(w.gaps.col(t).data());
    }
    // Q expansion: Q_z = ℓ_z + F_zᵀ V'_x (+ V'_θ), Q_zz = ℓ_zz + F_zᵀ V'_xx F_z + the θ blocks (+ V'_x·F_zz).
    const Eigen::Map<const MatXZ> Fz(w.jac[t].data());
    VecZ Qz = Eigen::Map<const VecZ>(w.cost_grad[t].data());
    Qz.noalias() += Fz.transpose() * Vy.template head<NX>();
    const MatXZ P = Vyy.template topLeftCorner<NX, NX>() * Fz;
    MatZZ Qzz = Eigen::Map<const MatZZ>(w.cost_hess[t].data());
    Qzz.noalias() += Fz.transpose() * P;
    if constexpr (NPO > 0) {
      Qz.template tail<NPO>() += Vy.template tail<NPO>();
      const Eigen::Matrix<double, NZ, NPO> FVxt = Fz.transpose() * Vyy.template topRightCorner<NX, NPO>();
      Qzz.template rightCols<NPO>() += FVxt;
      Qzz.template bottomRows<NPO>() += FVxt.transpose();
      Qzz.template bottomRightCorner<NPO, NPO>() += Vyy.template bottomRightCorner<NPO, NPO>();
    }
    if (w.second_order && w.contract_dynamics_hessians && w.reuse_dynamics_hessians) {
      Qzz += Eigen::Map<const MatZZ>(w.stage_dyn_hess[t].data());  // the first pass's (Workspace::stage_dyn_hess)
    } else if (w.second_order && w.contract_dynamics_hessians) {
      const auto x = w.X.col(t), u = w.U.col(t);
      const auto lambda = Vy.template head<NX>();
      if constexpr (NPO > 0) {
        p.dynamics(t).WeightedHessian(x, u, w.theta, lambda, w.dyn_hess);
      } else {
        p.dynamics(t).WeightedHessianWrtStateControl(x, u, w.theta, lambda, w.dyn_hess);
      }
      if (w.store_q && !w.use_active_set) Eigen::Map<MatZZ>(w.stage_dyn_hess[t].data()) = Eigen::Map<const MatZZ>(w.dyn_hess.data());
      Qzz += Eigen::Map<const MatZZ>(w.dyn_hess.data());
    } else if constexpr (NPO > 0) {
      if (w.theta_curvature) {  // V'_x·F_zz's θ columns and rows only (Workspace::theta_curvature)
        const Eigen::Map<Eigen::Matrix<double, NZ, NPO>> columns(w.dyn_theta_columns.data());
        p.dynamics(t).WeightedHessianParameterColumns(w.X.col(t), w.U.col(t), w.theta, Vy.template head<NX>(),
                                                      w.dyn_theta_columns);
        Qzz.template rightCols<NPO>() += columns;
        Qzz.template bottomLeftCorner<NPO, NX + NU>() += columns.template topRows<NX + NU>().transpose();
      }
    }
    const MatUU Quu = Qzz.template block<NU, NU>(NX, NX);
    const VecU Qu = Qz.template segment<NU>(NX);
    MatUY Quy;
    Quy.template leftCols<NX>() = Qzz.template block<NU, NX>(NX, 0);
    if constexpr (NPO > 0) Quy.template rightCols<NPO>() = Qzz.template block<NU, NPO>(NX, NX + NU);

    // Gains: the unconstrained minimiser of ½ δuᵀ(Q_uu + μI)δu + Q_uᵀδu if it is inside the
    // bounds (the box QP's own first answer), else the dynamic box QP.
    if (w.store_q) {  // (through maps: GCC 12 misreads a 1 × 1 fixed-to-dynamic copy as out of bounds)
      Eigen::Map<VecU>(w.stage_Qu[t].data()) = Qu;
      Eigen::Map<MatUU>(w.stage_Quu[t].data()) = Quu;
      Eigen::Map<MatUY>(w.stage_Quy[t].data()) = Quy;
    }
    // Under an active set (RefineActiveSet) the held rows sit on their bounds, the others are free.
    const bool holds = w.use_active_set && (w.active.col(t).array() != 0.0).any();
    MatUU Quu_reg = Quu;
    Quu_reg.diagonal().array() += mu;
    const Eigen::LLT<MatUU> llt(Quu_reg);
    VecU k;
    MatUY Ky;
    bool inside = false;
    if (llt.info() == Eigen::Success) {
      k = -llt.solve(Qu);
      const Bounds& b = p.control_bounds(t);
      const auto u = w.U.col(t);
      inside = w.use_active_set ? !holds
                                : ((u + k).array() >= b.lower.array()).all() && ((u + k).array() <= b.upper.array()).all();
    }
    if (inside) {
      Ky = -llt.solve(Quy);
      w.k[t] = k;
      w.expected_linear += k.dot(Qu);
      w.expected_quadratic += 0.5 * k.dot(Quu * k);
    } else {  // a bound binds (or Q_uu + μI is indefinite): the box QP, warm-started at the last k
      const Bounds& b = p.control_bounds(t);
      VecU lower = b.lower - w.U.col(t), upper = b.upper - w.U.col(t);
      if (w.use_active_set) HoldActiveRows(w.active.col(t), lower, upper);
      FixedBoxQp<NU> qp;
      k = w.k[t];
      if (!qp.Solve(Quu_reg, Qu, lower, upper, k)) return false;
      Ky = qp.FreeGains(Quy);
      w.k[t] = k;
      w.expected_linear += k.dot(Qu);
      w.expected_quadratic += 0.5 * k.dot(Quu * k);
    }
    w.K[t] = Ky.template leftCols<NX>();
    if constexpr (NPO > 0) w.M[t] = Ky.template rightCols<NPO>();

    // Value: V_y = Q_y + K_yᵀ Q_uu k + K_yᵀ Q_u + Q_yu k,  V_yy = Q_yy + K_yᵀ Q_uu K_y + K_yᵀ Q_uy + Q_yu K_y.
    VecY Qy;
    MatYY Qyy;
    Qy.template head<NX>() = Qz.template head<NX>();
    Qyy.template topLeftCorner<NX, NX>() = Qzz.template topLeftCorner<NX, NX>();
    if constexpr (NPO > 0) {
      Qy.template tail<NPO>() = Qz.template tail<NPO>();
      Qyy.template topRightCorner<NX, NPO>() = Qzz.template topRightCorner<NX, NPO>();
      Qyy.template bottomLeftCorner<NPO, NX>() = Qzz.template bottomLeftCorner<NPO, NX>();
      Qyy.template bottomRightCorner<NPO, NPO>() = Qzz.template bottomRightCorner<NPO, NPO>();
    }
    const MatUY QuuKy = Quu * Ky;
    Vy = Qy;
    Vy.noalias() += QuuKy.transpose() * k;
    Vy.noalias() += Ky.transpose() * Qu;
    Vy.noalias() += Quy.transpose() * k;
    MatYY S = Qyy;
    S.noalias() += Ky.transpose() * QuuKy;
    S.noalias() += Ky.transpose() * Quy;
    S.noalias() += Quy.transpose() * Ky;
    Vyy = 0.5 * (S + S.transpose());
  }
  w.Vy = Vy;
  w.Vyy = Vyy;
  return NPO == 0 || ParameterStep(p, mu, w);
}

// ReducedGradient's two recursions (pddp_workspace.cpp): λ (open loop) and π (in the last gains'
// coordinates), with the stage's blocks mapped onto fixed-size types.
template <int NX, int NU, int NPO>
void RunReducedGradient(const Problem& p, Workspace& w) {
  constexpr int NZ = NX + NU + NPO;
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;
  using VecP = Eigen::Matrix<double, NPO, 1>;
  using VecZ = Eigen::Matrix<double, NZ, 1>;
  using MatXZ = Eigen::Matrix<double, NX, NZ>;
  VecX lambda = Eigen::Map<const VecX>(w.terminal_grad.data());
  VecX pi = lambda;
  VecP theta_grad, policy_theta_grad;
  if constexpr (NPO > 0) {
    theta_grad = Eigen::Map<const VecP>(w.terminal_grad.data() + NX);
    policy_theta_grad = theta_grad;
  }
  for (int t = w.T - 1; t >= 0; --t) {
    const Eigen::Map<const MatXZ> Fz(w.jac[t].data());
    const Eigen::Map<const VecZ> l(w.cost_grad[t].data());
    const auto Fx = Fz.template leftCols<NX>();
    const auto Fu = Fz.template middleCols<NU>(NX);
    const VecU g_open = l.template segment<NU>(NX) + Fu.transpose() * lambda;
    const VecU g = l.template segment<NU>(NX) + Fu.transpose() * pi;
    Eigen::Map<VecU>(w.grad_U.col(t).data()) = g_open;
    Eigen::Map<VecU>(w.policy_grad_U.col(t).data()) = g;
    if constexpr (NPO > 0) {
      const auto Ftheta = Fz.template rightCols<NPO>();
      theta_grad += l.template tail<NPO>() + Ftheta.transpose() * lambda;
      policy_theta_grad += l.template tail<NPO>() + Ftheta.transpose() * pi;
    }
    const Bounds& b = p.control_bounds(t);
    VecU free_g;
    for (int i = 0; i < NU; ++i) {
      const double u = w.U(i, t);
      free_g[i] = (u <= b.lower[i] || u >= b.upper[i]) ? 0.0 : g[i];
    }
    const VecX next_lambda = l.template head<NX>() + Fx.transpose() * lambda;
    const VecX next_pi = l.template head<NX>() + Fx.transpose() * pi +
                         Eigen::Map<const Eigen::Matrix<double, NU, NX>>(w.K[t].data()).transpose() * free_g;
    if constexpr (NPO > 0) {
      policy_theta_grad += Eigen::Map<const Eigen::Matrix<double, NU, NPO>>(w.M[t].data()).transpose() * free_g;
    }
    lambda = next_lambda;
    pi = next_pi;
  }
  w.grad_theta.setZero();
  w.policy_grad_theta.setZero();
  if constexpr (NPO > 0) {
    w.grad_theta.head(NPO) = theta_grad;
    w.policy_grad_theta.head(NPO) = policy_theta_grad;
    if (p.has_parametric_initial_state()) {
      p.initial_state_model().Jacobian(w.theta, w.f, w.x0_jac);
      w.dx = lambda;
      w.policy_costate = pi;
      w.grad_theta.noalias() += w.x0_jac.transpose() * w.dx;
      w.policy_grad_theta.noalias() += w.x0_jac.transpose() * w.policy_costate;
    }
  }
}

}  // namespace

// The built-in tasks' sizes, with θ held fixed (npo = 0) and optimised (npo = np).
#define OCP_FIXED_SIZES(X) \
  X(2, 1, 0)               \
  X(2, 1, 1)               \
  X(2, 1, 2)               \
  X(2, 1, 3)               \
  X(3, 1, 0)               \
  X(3, 1, 1)               \
  X(4, 1, 0)               \
  X(4, 1, 1)               \
  X(4, 1, 2)               \
  X(4, 1, 3)               \
  X(4, 1, 4)               \
  X(4, 2, 0)               \
  X(4, 2, 1)               \
  X(6, 3, 0)               \
  X(6, 3, 3)               \
  X(6, 3, 4)               \
  X(12, 4, 0)              \
  X(12, 4, 3)              \
  X(12, 4, 5)

bool FixedSizeBackwardPass(const Problem& p, double mu, Workspace& w, bool* completed) {
#define OCP_FIXED_SIZE(NX, NU, NPO)                          \
  if (w.nx == NX && w.nu == NU && w.npo == NPO) {            \
    *completed = Run<NX, NU, NPO>(p, mu, w);                 \
    return true;                                             \
  }
  OCP_FIXED_SIZES(OCP_FIXED_SIZE)
#undef OCP_FIXED_SIZE
  return false;
}

bool FixedSizeReducedGradient(const Problem& p, Workspace& w) {
#define OCP_FIXED_SIZE(NX, NU, NPO)                          \
  if (w.nx == NX && w.nu == NU && w.npo == NPO) {            \
    RunReducedGradient<NX, NU, NPO>(p, w);                   \
    return true;                                             \
  }
  OCP_FIXED_SIZES(OCP_FIXED_SIZE)
#undef OCP_FIXED_SIZE
  return false;
}
#undef OCP_FIXED_SIZES

}  // namespace ocp::pddp
