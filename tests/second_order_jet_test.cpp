// SecondOrderJet against closed forms and finite differences, function by function.
#include "ocp/second_order_jet.h"

#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace ocp {
namespace {

using J = SecondOrderJet<2>;

// A test function of two variables, written once with generic lambdas.
struct Case {
  std::string name;
  std::function<double(double, double)> value;
  std::function<J(const J&, const J&)> jet;
  double x, y;
};

// Unqualified calls find std:: for double (these using-declarations) and ocp:: for jets (ADL).
#define OCP_STD_MATH                                                                          \
  using std::sin; using std::cos; using std::tan; using std::asin; using std::acos;           \
  using std::atan; using std::sinh; using std::cosh; using std::tanh; using std::exp;         \
  using std::log; using std::sqrt; using std::pow; using std::atan2; using std::hypot;        \
  using std::abs;
#define OCP_CASE(label, expr, x0, y0)                                                       \
  Case{label, [](double x, double y) { OCP_STD_MATH return (expr); },                        \
       [](const J& x, const J& y) -> J { OCP_STD_MATH return (expr); }, x0, y0}

std::vector<Case> Cases() {
  return {
      OCP_CASE("add_sub", x + y - 2.0 * x + 3.0 - y * 0.5, 0.3, -0.7),
      OCP_CASE("mul", x * y * x, 0.3, -0.7),
      OCP_CASE("div", x / y + 1.0 / x - y / 4.0, 0.8, -1.3),
      OCP_CASE("sin_cos_tan", sin(x * y) + cos(x) * tan(y), 0.4, 0.9),
      OCP_CASE("asin_acos_atan", asin(0.5 * x) + acos(0.3 * y) + atan(x * y), 0.4, -0.9),
      OCP_CASE("hyperbolic", sinh(x) * cosh(y) + tanh(x * y), 0.4, -0.9),
      OCP_CASE("exp_log_sqrt", exp(x) * log(y) + sqrt(x * y), 0.7, 1.9),
      OCP_CASE("pow", pow(x, 2.5) + pow(2.0, y) + pow(x, y), 0.7, 1.9),
      OCP_CASE("atan2", atan2(y, x) + atan2(x - 2.0, y), 0.7, -1.9),
      OCP_CASE("hypot_abs", hypot(x, y) + abs(y), 0.7, -1.9),
      OCP_CASE("compound", [&] { auto z = x; z *= y; z += 2.0; z /= (1.0 + y * y); z -= x; return z; }(), 0.7, -1.9),
  };
}
#undef OCP_CASE
#undef OCP_STD_MATH

TEST(SecondOrderJet, GradientAndHessianMatchFiniteDifferences) {
  const double h1 = 1e-6, h2 = 1e-4;
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    const J r = c.jet(J(c.x, 0), J(c.y, 1));
    const auto f = c.value;
    EXPECT_NEAR(r.a, f(c.x, c.y), 1e-14 * (1 + std::abs(r.a)));
    const double gx = (f(c.x + h1, c.y) - f(c.x - h1, c.y)) / (2 * h1);
    const double gy = (f(c.x, c.y + h1) - f(c.x, c.y - h1)) / (2 * h1);
    EXPECT_NEAR(r.v[0], gx, 1e-7 * (1 + std::abs(gx)));
    EXPECT_NEAR(r.v[1], gy, 1e-7 * (1 + std::abs(gy)));
    const double hxx = (f(c.x + h2, c.y) - 2 * f(c.x, c.y) + f(c.x - h2, c.y)) / (h2 * h2);
    const double hyy = (f(c.x, c.y + h2) - 2 * f(c.x, c.y) + f(c.x, c.y - h2)) / (h2 * h2);
    const double hxy = (f(c.x + h2, c.y + h2) - f(c.x + h2, c.y - h2) - f(c.x - h2, c.y + h2) +
                        f(c.x - h2, c.y - h2)) / (4 * h2 * h2);
    EXPECT_NEAR(r.h(0, 0), hxx, 1e-5 * (1 + std::abs(hxx)));
    EXPECT_NEAR(r.h(1, 1), hyy, 1e-5 * (1 + std::abs(hyy)));
    EXPECT_NEAR(r.h(0, 1), hxy, 1e-5 * (1 + std::abs(hxy)));
    EXPECT_EQ(r.h(0, 1), r.h(1, 0)) << "Hessian must be exactly symmetric";
  }
}

TEST(SecondOrderJet, ClosedFormsOfProductAndQuotient) {
  // f = x² y: ∇f = (2xy, x²), ∇²f = [2y 2x; 2x 0].
  const J x(3.0, 0), y(-2.0, 1);
  const J f = x * x * y;
  EXPECT_DOUBLE_EQ(f.a, -18.0);
  EXPECT_DOUBLE_EQ(f.v[0], -12.0);
  EXPECT_DOUBLE_EQ(f.v[1], 9.0);
  EXPECT_DOUBLE_EQ(f.h(0, 0), -4.0);
  EXPECT_DOUBLE_EQ(f.h(0, 1), 6.0);
  EXPECT_DOUBLE_EQ(f.h(1, 1), 0.0);
  // q = 1/y: q' = -1/y², q'' = 2/y³.
  const J q = 1.0 / y;
  EXPECT_DOUBLE_EQ(q.v[1], -0.25);
  EXPECT_DOUBLE_EQ(q.h(1, 1), -0.25);
}

TEST(SecondOrderJet, ComparesByValueAndMixesWithDoubles) {
  const J x(1.5, 0);
  EXPECT_TRUE(x > 1.0);
  EXPECT_TRUE(2.0 > x);
  EXPECT_TRUE(x == J(1.5));
  const J y = 2 * x + 1;  // ints convert like doubles
  EXPECT_DOUBLE_EQ(y.a, 4.0);
  EXPECT_DOUBLE_EQ(y.v[0], 2.0);
  EXPECT_TRUE(isfinite(y));
  EXPECT_FALSE(isfinite(log(J(-1.0, 0))));
}

TEST(SecondOrderJet, AgreesWithCeresJetOnFirstOrder) {
  using CJ = ceres::Jet<double, 2>;
  auto f = [](const auto& x, const auto& y) {
    using std::cos;
    using std::sin;
    return sin(x) * cos(y) / (1.0 + x * x) + sqrt(y);
  };
  const CJ c = f(CJ(0.4, 0), CJ(1.2, 1));
  const J s = f(J(0.4, 0), J(1.2, 1));
  EXPECT_NEAR(c.a, s.a, 1e-15);
  EXPECT_NEAR(c.v[0], s.v[0], 1e-15);
  EXPECT_NEAR(c.v[1], s.v[1], 1e-15);
}

TEST(SecondOrderJet, WorksInsideFixedSizeEigenTypes) {
  Eigen::Matrix<J, 2, 2> A;
  A << J(1.0, 0), J(2.0), J(3.0), J(4.0, 1);
  const Eigen::Matrix<J, 2, 1> b(J(1.0), J(1.0));
  const Eigen::Matrix<J, 2, 1> Ab = A * b;                 // (x + 2, 3 + y)
  const J quadratic = (A * b).dot(Ab);                     // (x+2)² + (3+y)²
  EXPECT_DOUBLE_EQ(Ab[0].a, 3.0);
  EXPECT_DOUBLE_EQ(quadratic.a, 9.0 + 49.0);
  EXPECT_DOUBLE_EQ(quadratic.v[0], 6.0);
  EXPECT_DOUBLE_EQ(quadratic.v[1], 14.0);
  EXPECT_DOUBLE_EQ(quadratic.h(0, 0), 2.0);
  EXPECT_DOUBLE_EQ(quadratic.h(0, 1), 0.0);
}

}  // namespace
}  // namespace ocp
