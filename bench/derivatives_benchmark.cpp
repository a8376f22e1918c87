// Cost of one stage's derivatives per task (Google Benchmark): value, Jacobian (ceres::Jet) and
// λ-weighted Hessian (SecondOrderJet) of the dynamics, gradient and Hessian of the stage cost.
#include <benchmark/benchmark.h>

#include "problems/registry.h"

namespace {

struct Point {
  explicit Point(const ocp::Problem& p)
      : x(p.nx()), u(p.initial_controls().col(0)), theta(p.nominal_theta()), lambda(ocp::Vector::Ones(p.nx())),
        next(p.nx()), jacobian(p.nx(), p.nx() + p.nu() + p.np()), hessian(jacobian.cols(), jacobian.cols()),
        gradient(jacobian.cols()) {
    p.InitialState(theta, x);
    x.array() += 0.1;
  }
  ocp::Vector x, u, theta, lambda, next;
  ocp::Matrix jacobian, hessian;
  ocp::Vector gradient;
};

void Register() {
  for (const auto& task : ocp::tasks::AllTasks()) {
    const auto problem = std::make_shared<ocp::Problem>(task.make({}));
    benchmark::RegisterBenchmark((task.name + "/dynamics_value").c_str(), [problem](benchmark::State& s) {
      Point pt(*problem);
      for (auto _ : s) {
        problem->dynamics(0).Evaluate(pt.x, pt.u, pt.theta, pt.next);
        benchmark::DoNotOptimize(pt.next.data());
      }
    });
    benchmark::RegisterBenchmark((task.name + "/dynamics_jacobian").c_str(), [problem](benchmark::State& s) {
      Point pt(*problem);
      for (auto _ : s) {
        problem->dynamics(0).Jacobian(pt.x, pt.u, pt.theta, pt.next, pt.jacobian);
        benchmark::DoNotOptimize(pt.jacobian.data());
      }
    });
    benchmark::RegisterBenchmark((task.name + "/dynamics_weighted_hessian").c_str(), [problem](benchmark::State& s) {
      Point pt(*problem);
      for (auto _ : s) {
        problem->dynamics(0).WeightedHessian(pt.x, pt.u, pt.theta, pt.lambda, pt.hessian);
        benchmark::DoNotOptimize(pt.hessian.data());
      }
    });
    benchmark::RegisterBenchmark((task.name + "/stage_cost_hessian").c_str(), [problem](benchmark::State& s) {
      Point pt(*problem);
      for (auto _ : s) {
        benchmark::DoNotOptimize(
            problem->stage_cost(0).GradientAndHessian(pt.x, pt.u, pt.theta, pt.gradient, pt.hessian));
      }
    });
  }
}

}  // namespace

int main(int argc, char** argv) {
  Register();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
