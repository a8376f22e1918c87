// Cost of one stage's derivatives per task, old engine beside new, as a CSV table:
//   build/bench/derivatives_benchmark results/derivatives.csv
// Columns (µs per call, median of 7 batches of ≥ 2 ms each, at stage 0 of the task's default
// horizon, x = x_0 + 0.1, u and θ the task's guess, λ = 1):
//   value_us                   F(x, u; θ)
//   jacobian_us                [F_x F_u F_θ] by ceres::Jet<nz>
//   jacobian_fixed_theta_us    [F_x F_u] by ceres::Jet<nx+nu> (θ held fixed: DDP, iLQR)
//   hessian_jet_us             λ·F_zz by SecondOrderJet<nz> (the engine before the tape)
//   hessian_tape_us            λ·F_zz by forward-over-reverse on the tape
//   hessian_tape_fixed_theta_us  the same over (x, u) only
//   cost_hessian_jet_us, cost_hessian_tape_us   ∇ℓ and ∇²ℓ, old and new
//   hessian_over_jacobian      hessian_tape_us / jacobian_us   (the target: ≤ 3)
//   tape_speedup               hessian_jet_us / hessian_tape_us
// Times are from one run on one machine: compare them within the table, never across machines.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <vector>

#include "microbenchmark.h"
#include "problems/ant.h"
#include "problems/registry.h"

using ocp::bench::MicrosecondsPerCall;
using ocp::bench::Use;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: derivatives_benchmark OUT.csv\n";
    return 2;
  }
  const std::string path = argv[1], partial = path + ".partial";
  std::ofstream out(partial);
  if (!out) {
    std::cerr << "derivatives_benchmark: cannot write " << partial << "\n";
    return 2;
  }
  out << "task,nx,nu,np,derivative_source,value_us,jacobian_us,jacobian_fixed_theta_us,hessian_jet_us,"
         "hessian_tape_us,hessian_tape_fixed_theta_us,cost_hessian_jet_us,cost_hessian_tape_us,"
         "hessian_over_jacobian,tape_speedup\n";
  for (const auto& task : ocp::tasks::AllTasks()) {
    const ocp::Problem p = task.make({});
    const ocp::DynamicsModel& F = p.dynamics(0);
    const ocp::CostModel& l = p.stage_cost(0);
    const int nx = p.nx(), nu = p.nu(), np = p.np(), nz = nx + nu + np, nw = nx + nu;
    ocp::Vector x(nx), next(nx), gradient(nz), gradient_w(nw);
    p.InitialState(p.nominal_theta(), x);
    x.array() += 0.1;
    const ocp::Vector u = p.initial_controls().col(0), theta = p.nominal_theta(), lambda = ocp::Vector::Ones(nx);
    ocp::Matrix jacobian(nx, nz), jacobian_w(nx, nw), hessian(nz, nz), hessian_w(nw, nw);
    std::cerr << "derivatives: " << task.name << "\n";

    const double value = MicrosecondsPerCall([&] { F.Evaluate(x, u, theta, next); Use(next.data()); });
    const double jac = MicrosecondsPerCall([&] { F.Jacobian(x, u, theta, next, jacobian); Use(jacobian.data()); });
    const double jac_w = MicrosecondsPerCall([&] {
      F.JacobianWrtStateControl(x, u, theta, next, jacobian_w);
      Use(jacobian_w.data());
    });
    const bool has_reference = F.WeightedHessianReference(x, u, theta, lambda, hessian);
    const double hess_jet = has_reference ? MicrosecondsPerCall([&] {
      F.WeightedHessianReference(x, u, theta, lambda, hessian);
      Use(hessian.data());
    })
                                          : -1.0;
    // A model without second derivatives (the ant: MuJoCo's first derivatives only) gets -1.
    const bool second = F.HasSecondDerivatives();
    const double hess_tape = second ? MicrosecondsPerCall([&] {
      F.WeightedHessian(x, u, theta, lambda, hessian);
      Use(hessian.data());
    })
                                    : -1.0;
    const double hess_tape_w = second ? MicrosecondsPerCall([&] {
      F.WeightedHessianWrtStateControl(x, u, theta, lambda, hessian_w);
      Use(hessian_w.data());
    })
                                      : -1.0;
    const bool cost_reference = l.GradientAndHessianReference(x, u, theta, gradient, hessian);
    const double cost_jet = cost_reference ? MicrosecondsPerCall([&] {
      l.GradientAndHessianReference(x, u, theta, gradient, hessian);
      Use(hessian.data());
    })
                                           : -1.0;
    const double cost_tape = MicrosecondsPerCall([&] { l.GradientAndHessian(x, u, theta, gradient, hessian); Use(hessian.data()); });
    char row[512];
    std::snprintf(row, sizeof row, "%s,%d,%d,%d,%s,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.3g,%.3g\n",
                  task.name.c_str(), nx, nu, np, ocp::DerivativeSourceName(F.derivative_source()).c_str(), value, jac,
                  jac_w, hess_jet, hess_tape, hess_tape_w, cost_jet, cost_tape, second ? hess_tape / jac : -1.0,
                  has_reference ? hess_jet / hess_tape : -1.0);
    out << row;
  }
  if (ocp::tasks::HaveMujoco()) {
    // The ant's step before the tangent space: 29 raw coordinates (with the quaternion), the
    // project's central differences of the whole stage — beside the task's row above, at the
    // same physical state (the task's x_0 + 0.1 in tangent coordinates) and guess.
    const auto F = ocp::tasks::MakeAntDynamics();
    const ocp::Problem ant = ocp::tasks::MakeAnt();
    const ocp::tasks::AntTask task = ocp::tasks::MakeAntTask();
    const ocp::Vector x = ocp::tasks::AntRawState(task.x0.array() + 0.1, task.q_ref);
    const ocp::Vector u = ant.initial_controls().col(0), theta = ant.nominal_theta();
    ocp::Vector next(F->nx());
    ocp::Matrix jacobian(F->nx(), F->nz()), jacobian_w(F->nx(), F->nx() + F->nu());
    std::cerr << "derivatives: ant_raw_coordinates\n";
    const double value = MicrosecondsPerCall([&] { F->Evaluate(x, u, theta, next); Use(next.data()); });
    const double jac = MicrosecondsPerCall([&] { F->Jacobian(x, u, theta, next, jacobian); Use(jacobian.data()); });
    const double jac_w = MicrosecondsPerCall([&] {
      F->JacobianWrtStateControl(x, u, theta, next, jacobian_w);
      Use(jacobian_w.data());
    });
    char row[512];
    std::snprintf(row, sizeof row, "ant_raw_coordinates,%d,%d,%d,finite-difference,%.4g,%.4g,%.4g,-1,-1,-1,-1,-1,-1,-1\n",
                  F->nx(), F->nu(), F->np(), value, jac, jac_w);
    out << row;
  }
  out.close();
  if (!out || std::rename(partial.c_str(), path.c_str()) != 0) {
    std::cerr << "derivatives_benchmark: cannot write " << path << "\n";
    return 2;
  }
  std::cerr << "derivatives: wrote " << path << "\n";
  return 0;
}
