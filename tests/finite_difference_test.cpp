// The finite-difference models (the black-box path and the derivative checker's reference)
// against closed-form derivatives.
#include "ocp/finite_difference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "black_box_fixture.h"
#include "ocp/derivative_check.h"

namespace ocp {
namespace {

// F(x, u; p) = (x0 x1 + p0 sin u0, exp(x0) u0): evaluate-only, with closed-form derivatives
// written out in the tests.
class BlackBox final : public DynamicsModel {
 public:
  BlackBox() : DynamicsModel(2, 1, 1) {}
  void Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                VectorRef out) const override {
    out[0] = x[0] * x[1] + p[0] * std::sin(u[0]);
    out[1] = std::exp(x[0]) * u[0];
  }
  void Jacobian(const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef&, VectorRef,
                MatrixRef) const override {
    throw std::logic_error("evaluate-only model");
  }
  void WeightedHessian(const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef&,
                       MatrixRef) const override {
    throw std::logic_error("evaluate-only model");
  }
  DerivativeSource derivative_source() const override { return DerivativeSource::kAnalytic; }
};

class FiniteDifferenceTest : public ::testing::Test {
 protected:
  Vector x = (Vector(2) << 0.3, -1.2).finished();
  Vector u = Vector::Constant(1, 0.7);
  Vector p = Vector::Constant(1, 2.0);
  Vector lambda = (Vector(2) << 1.5, -0.5).finished();

  Matrix ExactJacobian() const {
    Matrix J(2, 4);
    J << x[1], x[0], p[0] * std::cos(u[0]), std::sin(u[0]),  //
        std::exp(x[0]) * u[0], 0.0, std::exp(x[0]), 0.0;
    return J;
  }
  // Σ λ_i ∇² F_i in z = (x0, x1, u0, p0).
  Matrix ExactWeightedHessian() const {
    Matrix H = Matrix::Zero(4, 4);
    H(0, 1) = H(1, 0) = lambda[0];
    H(2, 2) = -lambda[0] * p[0] * std::sin(u[0]);
    H(2, 3) = H(3, 2) = lambda[0] * std::cos(u[0]);
    H(0, 0) = lambda[1] * std::exp(x[0]) * u[0];
    H(0, 2) = H(2, 0) = lambda[1] * std::exp(x[0]);
    return H;
  }
};

TEST_F(FiniteDifferenceTest, CentralJacobianAndHessian) {
  const FiniteDifferenceDynamics fd(std::make_shared<BlackBox>());
  Vector f(2);
  Matrix J(2, 4), H(4, 4);
  fd.Jacobian(x, u, p, f, J);
  fd.WeightedHessian(x, u, p, lambda, H);
  EXPECT_LT((J - ExactJacobian()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((H - ExactWeightedHessian()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(fd.derivative_source(), DerivativeSource::kFiniteDifference);
  EXPECT_TRUE(fd.HasSecondDerivatives());

  // The default SecondOrderDerivatives (unit-vector contractions) on a black-box model.
  Matrix J2(2, 4), tensor(8, 4);
  fd.SecondOrderDerivatives(x, u, p, f, J2, tensor);
  const Matrix contracted = lambda[0] * tensor.topRows(4) + lambda[1] * tensor.bottomRows(4);
  EXPECT_LT((contracted - ExactWeightedHessian()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((J2 - ExactJacobian()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(FiniteDifferenceTest, ForwardSchemeIsFirstOrderAccurate) {
  FiniteDifferenceOptions options;
  options.scheme = FiniteDifferenceOptions::Scheme::kForward;
  options.second_order = false;
  const FiniteDifferenceDynamics fd(std::make_shared<BlackBox>(), options);
  Vector f(2);
  Matrix J(2, 4), H(4, 4);
  fd.Jacobian(x, u, p, f, J);
  const double error = (J - ExactJacobian()).cwiseAbs().maxCoeff();
  EXPECT_LT(error, 1e-6);
  EXPECT_GT(error, 1e-12);  // really the forward rule, not the central one
  EXPECT_FALSE(fd.HasSecondDerivatives());
  fd.WeightedHessian(x, u, p, lambda, H);
  EXPECT_EQ(H, Matrix::Zero(4, 4));
}

TEST_F(FiniteDifferenceTest, CheckerFlagsAWrongDerivative) {
  // A model whose Jacobian is off by 1e-3 in one entry must fail the check.
  class Wrong final : public DynamicsModel {
   public:
    Wrong() : DynamicsModel(2, 1, 1) {}
    void Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                  VectorRef out) const override {
      box_.Evaluate(x, u, p, out);
    }
    void Jacobian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, VectorRef out,
                  MatrixRef J) const override {
      FiniteDifferenceDynamics(std::make_shared<BlackBox>()).Jacobian(x, u, p, out, J);
      J(1, 0) += 1e-3;
    }
    void WeightedHessian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                         const ConstVectorRef& l, MatrixRef H) const override {
      FiniteDifferenceDynamics(std::make_shared<BlackBox>()).WeightedHessian(x, u, p, l, H);
    }
    DerivativeSource derivative_source() const override { return DerivativeSource::kAnalytic; }
    BlackBox box_;
  };
  const DerivativeCheckResult r = CheckDynamicsDerivatives(Wrong{}, x, u, p, lambda);
  EXPECT_GT(r.first_order_error, 5e-4);
  EXPECT_LT(r.second_order_error, 1e-6);
  EXPECT_NE(r.Summary().find("worst at 1,0"), std::string::npos) << r.Summary();
}

// A model with first derivatives only (a physics engine's): its Jacobian is checked, its missing
// second derivatives are said to be missing, not asked for (its WeightedHessian throws).
TEST(DerivativeCheck, FirstOrderOnlyModelChecksItsJacobian) {
  const Vector x = Vector::Constant(2, 0.3), u = Vector::Constant(1, -0.2), p = Vector::Constant(1, 1.5);
  const testing_fixtures::FirstOrderOnly model(
      std::make_shared<const FiniteDifferenceDynamics>(std::make_shared<const BlackBox>()));
  DerivativeCheckResult r;
  ASSERT_NO_THROW(r = CheckDynamicsDerivatives(model, x, u, p, Vector::Ones(2)));
  EXPECT_FALSE(r.second_order_checked);
  EXPECT_LT(r.first_order_error, 1e-8);
  EXPECT_EQ(r.model_second.size(), 0);
  EXPECT_NE(r.Summary().find("no second derivatives"), std::string::npos) << r.Summary();
}

TEST(FiniteDifferenceModels, RejectNullModels) {
  EXPECT_THROW(FiniteDifferenceDynamics(nullptr), InvalidProblemError);
  EXPECT_THROW(FiniteDifferenceCost(nullptr), InvalidProblemError);
}

}  // namespace
}  // namespace ocp
