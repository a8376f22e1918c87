// One DDP/PDDP iteration's parts against its floor, per task, as a CSV table:
//   build/bench/pddp_backward_benchmark results/pddp_backward_benchmark.csv
// For cartpole, quadrotor and acrobot at T = 100, θ held fixed (DDP) and co-optimised (PDDP),
// along the rollout of the task's initial guess, µs per call (median of 7 batches of ≥ 2 ms);
// mu_gn, mu_full: the regularisation at which each backward pass completes there:
//   derivatives_us       first-order derivatives of every stage (EvaluateDerivatives)
//   backward_gn_us       a Gauss-Newton backward pass (iLQR / PDDP-GN)
//   backward_full_us     a full second-order backward pass, V'_x·F_zz contracted at each stage
//   forward_us           one rollout of the forward pass (ε = 1)
//   riccati_floor_us     a bare fixed-size Riccati recursion of the same dimensions on the same
//                        Jacobians (no cost expansion, no box QP, no second-order term)
//   old_hessians_us      the dynamics' per-output Hessians of every stage by SecondOrderJet
//                        (what a full iteration paid before the tape, on top of the Jacobians)
//   iteration_full_us    derivatives + backward_full + forward
//   floor_us             derivatives + riccati_floor
//   full_over_floor      iteration_full_us / floor_us (the target: ≤ 1.5)
//   backward_over_riccati  backward_gn_us / riccati_floor_us (target: ≤ 2)
#include <Eigen/Cholesky>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <vector>

#include "ddp/pddp_workspace.h"
#include "ocp/shooting_form.h"
#include "microbenchmark.h"
#include "problems/registry.h"

namespace {

using ocp::bench::MicrosecondsPerCall;
using ocp::bench::Use;

constexpr int kT = 100;

// The floor: V_T = Φ_yy; per stage Q = ℓ_zz + Gᵀ V G with G = [[F_x F_u F_θ]; [0 0 I]],
// K = -Q_uu⁻¹ Q_uy, V = Q_yy + Q_uyᵀ K; all fixed-size (y = (x, θ optimised)).
template <int NX, int NU, int NP>
double RiccatiFloor(const ocp::pddp::Workspace& w) {
  constexpr int NY = NX + NP, NZ = NX + NU + NP;
  using MatY = Eigen::Matrix<double, NY, NY>;
  using MatZ = Eigen::Matrix<double, NZ, NZ>;
  std::vector<Eigen::Matrix<double, NY, NZ>> G(kT);
  std::vector<MatZ> L(kT);
  for (int t = 0; t < kT; ++t) {
    G[t].setZero();
    G[t].template topRows<NX>() = w.jac[t];
    G[t].template bottomRightCorner<NP, NP>().setIdentity();
    L[t] = w.cost_hess[t];
  }
  const MatY VT = w.terminal_hess;
  std::vector<Eigen::Matrix<double, NU, NY>> K(kT);
  return MicrosecondsPerCall([&] {
    MatY V = VT;
    for (int t = kT - 1; t >= 0; --t) {
      const MatZ Q = L[t] + G[t].transpose() * V * G[t];
      const Eigen::Matrix<double, NU, NU> Quu = Q.template block<NU, NU>(NX, NX);
      Eigen::Matrix<double, NU, NY> Quy;
      Quy << Q.template block<NU, NX>(NX, 0), Q.template block<NU, NP>(NX, NX + NU);
      MatY Qyy;
      Qyy << Q.template topLeftCorner<NX, NX>(), Q.template topRightCorner<NX, NP>(),
          Q.template bottomLeftCorner<NP, NX>(), Q.template bottomRightCorner<NP, NP>();
      K[t] = -Quu.llt().solve(Quy);
      V = Qyy + Quy.transpose() * K[t];
    }
    Use(K[0].data());
  });
}

struct Workspaces {
  Workspaces(const ocp::Problem& p, int npo) : gn(p, npo, false), full(p, npo, true) {
    for (ocp::pddp::Workspace* w : {&gn, &full}) {
      ocp::ShootingForm(p).Rollout(p.initial_controls(), p.nominal_theta(), w->X);
      w->U = p.initial_controls();
      w->theta = p.nominal_theta();
      ocp::pddp::EvaluateDerivatives(p, *w);
    }
  }
  ocp::pddp::Workspace gn, full;
};

template <int NX, int NU, int NP>
void Row(std::ofstream& out, const std::string& task, bool optimise_theta) {
  const ocp::Problem p = ocp::tasks::FindTask(task).make({kT});
  const int npo = optimise_theta ? p.np() : 0;
  std::cerr << "pddp_backward_benchmark: " << task << (optimise_theta ? " (pddp)" : " (ddp)") << "\n";
  Workspaces w(p, npo);
  // Each pass is timed at the smallest μ = 10^k ≥ 1e-6 at which it completes (every Q_uu positive
  // definite), as the solver would retry: a pass that stops at an indefinite stage is not timed.
  auto completing_mu = [&](ocp::pddp::Workspace& ws) {
    double mu = 1e-6;
    while (!ocp::pddp::BackwardPass(p, mu, ws) && mu < 1e12) mu *= 10.0;
    return mu;
  };
  const double mu_gn = completing_mu(w.gn), mu_full = completing_mu(w.full);
  const double derivatives = MicrosecondsPerCall([&] { ocp::pddp::EvaluateDerivatives(p, w.gn); Use(w.gn.jac[0].data()); });
  const double backward_gn = MicrosecondsPerCall([&] { Use(&w.gn); ocp::pddp::BackwardPass(p, mu_gn, w.gn); });
  const double backward_full = MicrosecondsPerCall([&] { Use(&w.full); ocp::pddp::BackwardPass(p, mu_full, w.full); });
  ocp::pddp::BackwardPass(p, mu_gn, w.gn);
  const double forward = MicrosecondsPerCall([&] { Use(&w.gn); ocp::pddp::ForwardPass(p, 1.0, w.gn); });
  const double riccati = optimise_theta ? RiccatiFloor<NX, NU, NP>(w.gn) : RiccatiFloor<NX, NU, 0>(w.gn);
  const int nz = p.nx() + p.nu() + p.np();
  ocp::Vector next(p.nx());
  ocp::Matrix jacobian(p.nx(), nz), hessians(p.nx() * nz, nz);
  const double old_hessians = MicrosecondsPerCall([&] {
    for (int t = 0; t < kT; ++t)
      p.dynamics(t).SecondOrderDerivatives(w.gn.X.col(t), w.gn.U.col(t), w.gn.theta, next, jacobian, hessians);
    Use(hessians.data());
  });
  const double iteration = derivatives + backward_full + forward, floor = derivatives + riccati;
  char row[512];
  std::snprintf(row, sizeof row, "%s,%s,%d,%d,%d,%d,%.0e,%.0e,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.3g,%.3g\n",
                task.c_str(), optimise_theta ? "pddp" : "ddp", kT, p.nx(), p.nu(), npo, mu_gn, mu_full, derivatives,
                backward_gn, backward_full, forward, riccati, old_hessians, iteration, floor, iteration / floor,
                backward_gn / riccati);
  out << row;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: pddp_backward_benchmark OUT.csv\n";
    return 2;
  }
  const std::string path = argv[1], partial = path + ".partial";
  std::ofstream out(partial);
  if (!out) {
    std::cerr << "pddp_backward_benchmark: cannot write " << partial << "\n";
    return 2;
  }
  out << "task,mode,horizon,nx,nu,np_optimised,mu_gn,mu_full,derivatives_us,backward_gn_us,backward_full_us,forward_us,"
         "riccati_floor_us,old_hessians_us,iteration_full_us,floor_us,full_over_floor,backward_over_riccati\n";
  for (bool theta : {false, true}) {
    Row<4, 1, 3>(out, "cartpole", theta);
    Row<12, 4, 5>(out, "quadrotor", theta);
    Row<4, 1, 4>(out, "acrobot", theta);
  }
  out.close();
  if (!out || std::rename(partial.c_str(), path.c_str()) != 0) {
    std::cerr << "pddp_backward_benchmark: cannot write " << path << "\n";
    return 2;
  }
  return 0;
}
