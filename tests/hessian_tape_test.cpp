// The tape's two ways to λ·∇²F — the reverse tangent sweep and, for few directions, the outer
// products of forward tangents (HessianTape::ReverseHessian) — against each other and against
// dense second-order jets, on a function that records every kind of node.
#include "ocp/hessian_tape.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "ocp/second_order_jet.h"

namespace ocp {
namespace {

// Two outputs of five variables: linear combinations, products (x·x among them), unary and
// binary elementary functions, constants folded into affine images, a variable used twice.
template <class T>
void TestFunction(const T* z, T* out) {
  using std::atan2;
  using std::exp;
  using std::pow;
  using std::sin;
  using std::sqrt;
  const T a = z[0] + 0.5 * z[1] - 2.0;  // an affine image of one node
  const T b = z[2] * z[2] + z[3] / (1.5 + z[4] * z[4]);
  const T c = sin(a * z[3]) + exp(0.3 * z[4]) * z[1];
  out[0] = a * b + atan2(z[1], 2.0 + z[0]) + pow(1.0 + z[2] * z[2], 1.5);
  out[1] = c * c - sqrt(2.0 + z[0] * z[0]) + 3.0 * z[4] - b;
}

template <int N>
void Compare(int active) {
  static_assert(N >= 5);
  const std::array<double, 5> z0 = {0.3, -0.7, 1.1, 0.4, -0.9};
  const std::array<double, 2> weights = {0.8, -1.3};

  // Dense second-order jets: the reference.
  using Jet = SecondOrderJet<N>;
  std::array<Jet, 5> zj;
  for (int i = 0; i < 5; ++i) zj[i] = i < active ? Jet(z0[i], i) : Jet(z0[i]);
  std::array<Jet, 2> oj;
  TestFunction(zj.data(), oj.data());
  const typename Jet::Hessian reference = weights[0] * oj[0].h + weights[1] * oj[1].h;

  HessianTape<N> tape;
  std::array<TapedScalar<N>, 5> zt;
  for (int i = 0; i < 5; ++i) zt[i] = i < active ? tape.Input(z0[i], i) : TapedScalar<N>(z0[i]);
  std::array<TapedScalar<N>, 2> ot;
  TestFunction(zt.data(), ot.data());
  typename HessianTape<N>::Hessian hessian;
  tape.ReverseHessian(ot.data(), weights.data(), 2, hessian);
  const double scale = reference.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0.1);
  EXPECT_LE((hessian - reference).cwiseAbs().maxCoeff(), 1e-13 * scale);
  EXPECT_EQ(hessian, hessian.transpose());

  // The reverse tangent sweep on the same tape: its input rows are the same Hessian, and both
  // leave the same gradient.
  std::array<double, 5> gradient{};
  for (int i = 0; i < active; ++i) gradient[i] = tape.Gradient(zt[i].index);
  tape.Reverse(ot.data(), weights.data(), 2);
  for (int i = 0; i < active; ++i) {
    EXPECT_LE((tape.HessianRow(zt[i].index).transpose() - reference.row(i)).cwiseAbs().maxCoeff(), 1e-13 * scale);
    EXPECT_EQ(tape.Gradient(zt[i].index), gradient[i]);
    const double jet_gradient = weights[0] * oj[0].v[i] + weights[1] * oj[1].v[i];
    EXPECT_NEAR(gradient[i], jet_gradient, 1e-13 * (1.0 + std::abs(jet_gradient)));
  }
}

TEST(HessianTape, OuterProductsMatchTheTangentSweepAndDenseJets) {
  static_assert(5 <= kOuterProductMaxDirections, "N = 5 takes the outer-product form");
  Compare<5>(5);
  Compare<5>(4);  // the last variable a constant: its row and column stay zero
}

TEST(HessianTape, TheTangentSweepFormMatchesDenseJets) {
  static_assert(8 > kOuterProductMaxDirections, "N = 8 takes the tangent-sweep form");
  Compare<8>(5);  // three directions never seeded
}

}  // namespace
}  // namespace ocp
