// A model as a black box that has only first derivatives (a physics engine's, e.g. MuJoCo's
// transition differences): it forwards Evaluate and Jacobian to another model and has no
// second derivatives at all — its WeightedHessian throws, so a solver that asks for them fails.
#pragma once

#include <memory>
#include <stdexcept>

#include "ocp/problem.h"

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

}  // namespace ocp::testing_fixtures
