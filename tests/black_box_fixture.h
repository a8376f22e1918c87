// A model as a black box that has only first derivatives (a physics engine's, e.g. MuJoCo's
// transition differences): it forwards Evaluate and Jacobian to another model and has no
// second derivatives at all — its WeightedHessian throws, so a solver that asks for them fails.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "ocp/problem.h"
#include "ocp/solve_report.h"
#include "problems/registry.h"

namespace ocp::testing_fixtures {

class FirstOrderOnly final : public DynamicsModel {
 public:
  explicit FirstOrderOnly(std::shared_ptr<const DynamicsModel> base)
      : DynamicsModel(base->nx(), base->nu(), base->np()), base_(std::move(base)) {}
  void Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, VectorRef x_next) const override {
    base_->Evaluate(x, u, p, x_next);
  }
  void Jacobian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, VectorRef x_next,
                MatrixRef jacobian) const override {
    base_->Jacobian(x, u, p, x_next, jacobian);
  }
  void WeightedHessian(const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef&,
                       MatrixRef) const override {
    throw std::logic_error("FirstOrderOnly has no second derivatives");
  }
  bool HasSecondDerivatives() const override { return false; }
  DerivativeSource derivative_source() const override { return DerivativeSource::kFiniteDifference; }

 private:
  std::shared_ptr<const DynamicsModel> base_;
};

// The problem with every stage's dynamics wrapped in FirstOrderOnly.
inline Problem WithFirstOrderOnlyDynamics(const Problem& problem) {
  ProblemDefinition def = problem.definition();
  for (Stage& stage : def.stages) stage.dynamics = std::make_shared<const FirstOrderOnly>(stage.dynamics);
  return Problem(std::move(def));
}

// A transcription solver on the LQR and the pendulum swing-up, with exact dynamics and with the
// same dynamics as FirstOrderOnly: the second run must say it used the Gauss-Newton Hessian and
// reach the first's optimum (exactly on the LQR, to the tolerance on the swing-up).
inline void ExpectGaussNewtonHessianReachesTheExactOptimum(const std::function<SolveReport(const Problem&)>& solve) {
  for (const std::string task : {"lqr", "pendulum"}) {
    const Problem exact = tasks::FindTask(task).make({});
    const SolveReport reference = solve(exact);
    const SolveReport r = solve(WithFirstOrderOnlyDynamics(exact));
    ASSERT_EQ(reference.status, SolveStatus::kConverged) << task << ": " << reference.reason;
    ASSERT_EQ(r.status, SolveStatus::kConverged) << task << ": " << r.reason;
    std::printf("%s, %s: exact Hessian %.10f (%d it), Gauss-Newton %.10f (%d it)\n", r.solver.c_str(), task.c_str(),
                reference.cost, reference.iterations, r.cost, r.iterations);
    EXPECT_NEAR(r.cost, reference.cost, 1e-7 * reference.cost) << task;
    EXPECT_LT(r.max_defect, 1e-7) << task;
    EXPECT_NE(r.derivative_source.find("Gauss-Newton Hessian"), std::string::npos) << r.derivative_source;
    EXPECT_EQ(reference.derivative_source.find("Gauss-Newton"), std::string::npos) << reference.derivative_source;
  }
}

}  // namespace ocp::testing_fixtures
