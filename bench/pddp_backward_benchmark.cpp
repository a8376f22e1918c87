// One PDDP iteration's parts on cartpole (T = 100, θ optimised: nx = 4, nu = 1, np = 3) against
// the floor: a bare fixed-size Riccati recursion over y = (x, θ) with the same dimensions and
// the same Jacobians (no cost expansion, no box QP, no dynamics Hessian).
//   build/bench/pddp_backward_benchmark [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>

#include "ddp/pddp_workspace.h"
#include "ocp/shooting_form.h"
#include "problems/cartpole.h"

namespace {

constexpr int kNx = 4, kNu = 1, kNp = 3, kNy = kNx + kNp, kT = 100;

struct Fixture {
  explicit Fixture(bool second_order = false) : problem(ocp::tasks::MakeCartpole({kT})), w(problem, kNp, second_order) {
    ocp::ShootingForm(problem).Rollout(problem.initial_controls(), problem.nominal_theta(), w.X);
    w.U = problem.initial_controls();
    w.theta = problem.nominal_theta();
    ocp::pddp::EvaluateDerivatives(problem, w);
  }
  ocp::Problem problem;
  ocp::pddp::Workspace w;
};

void Derivatives(benchmark::State& state, bool second_order) {
  Fixture f(second_order);
  for (auto _ : state) {
    ocp::pddp::EvaluateDerivatives(f.problem, f.w);
    benchmark::DoNotOptimize(f.w.jac[0].data());
  }
}

void BackwardPass(benchmark::State& state, bool second_order) {
  Fixture f(second_order);
  for (auto _ : state) {
    benchmark::DoNotOptimize(ocp::pddp::BackwardPass(f.problem, 1e-6, f.w));
  }
}

void ForwardPass(benchmark::State& state) {
  Fixture f;
  ocp::pddp::BackwardPass(f.problem, 1e-6, f.w);
  for (auto _ : state) benchmark::DoNotOptimize(ocp::pddp::ForwardPass(f.problem, 1.0, f.w));
}

// The floor: V_T = Φ_yy; per stage Q = ℓ + Gᵀ V G with G = [[F_x F_u F_θ]; [0 0 I]],
// K = -Q_uu⁻¹ Q_uy, V = Q_yy + Q_uyᵀ K; all fixed-size.
void RiccatiFloor(benchmark::State& state) {
  Fixture f;
  using MatY = Eigen::Matrix<double, kNy, kNy>;
  using MatZ = Eigen::Matrix<double, kNx + kNu + kNp, kNx + kNu + kNp>;
  std::vector<Eigen::Matrix<double, kNy, kNx + kNu + kNp>> G(kT);
  std::vector<MatZ> L(kT);
  for (int t = 0; t < kT; ++t) {
    G[t].setZero();
    G[t].topRows<kNx>() = f.w.jac[t];
    G[t].bottomRightCorner<kNp, kNp>().setIdentity();
    L[t] = f.w.cost_hess[t];
  }
  const MatY VT = f.w.terminal_hess;
  std::vector<Eigen::Matrix<double, kNu, kNy>> K(kT);
  for (auto _ : state) {
    MatY V = VT;
    for (int t = kT - 1; t >= 0; --t) {
      const MatZ Q = L[t] + G[t].transpose() * V * G[t];
      const Eigen::Matrix<double, kNu, kNu> Quu = Q.block<kNu, kNu>(kNx, kNx);
      Eigen::Matrix<double, kNu, kNy> Quy;
      Quy << Q.block<kNu, kNx>(kNx, 0), Q.block<kNu, kNp>(kNx, kNx + kNu);
      MatY Qyy;
      Qyy << Q.topLeftCorner<kNx, kNx>(), Q.topRightCorner<kNx, kNp>(), Q.bottomLeftCorner<kNp, kNx>(),
          Q.bottomRightCorner<kNp, kNp>();
      K[t] = -Quu.llt().solve(Quy);
      V = Qyy + Quy.transpose() * K[t];
    }
    benchmark::DoNotOptimize(K[0].data());
  }
}

BENCHMARK_CAPTURE(Derivatives, first_order, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Derivatives, with_dynamics_hessians, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BackwardPass, gauss_newton, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BackwardPass, full_second_order, true)->Unit(benchmark::kMicrosecond);
BENCHMARK(ForwardPass)->Unit(benchmark::kMicrosecond);
BENCHMARK(RiccatiFloor)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
