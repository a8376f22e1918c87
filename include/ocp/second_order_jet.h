// SecondOrderJet<N>: a forward-mode scalar carrying a value, its gradient and its Hessian
// with respect to N seeded inputs.
//
// Why not nested ceres::Jet: a ceres::Jet<ceres::Jet<double,N>,N> cannot be constructed from
// a double, so model code written as `T(0.5) * x` (the Ceres idiom) does not compile for it.
// This type converts implicitly from double and mixes with doubles in every operator, so one
// templated model source compiles with double, ceres::Jet<double,N> and SecondOrderJet<N>.
// It also propagates the Hessian directly (one N×N update per operation) instead of the
// (N+1)² inner jets of the nested form.
//
// Rules used (a, g, H = value, gradient, Hessian of an argument):
//   unary  φ(f):   (φ(a), φ'(a) g, φ'(a) H + φ''(a) g gᵀ)
//   binary φ(f,k): gradient φ_f g_f + φ_k g_k,
//                  Hessian  φ_f H_f + φ_k H_k + φ_ff g_f g_fᵀ + φ_kk g_k g_kᵀ
//                           + φ_fk (g_f g_kᵀ + g_k g_fᵀ)
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <ostream>

#include "ocp/derivative_scalar_support.h"
#include "ocp/elementary_derivatives.h"

namespace ocp {

template <int N>
struct SecondOrderJet {
  static_assert(N > 0, "SecondOrderJet needs at least one seeded input");
  using Gradient = Eigen::Matrix<double, N, 1>;
  using Hessian = Eigen::Matrix<double, N, N>;

  double a;   // value
  Gradient v; // gradient with respect to the seeded inputs
  Hessian h;  // Hessian with respect to the seeded inputs (symmetric)

  SecondOrderJet() : a(0.0), v(Gradient::Zero()), h(Hessian::Zero()) {}
  // A constant: implicit, so that `T(2.0)`, `2.0 * x` and `x + 1` all work in model code.
  SecondOrderJet(double value) : a(value), v(Gradient::Zero()), h(Hessian::Zero()) {}  // NOLINT
  // The k-th seeded input with the given value.
  SecondOrderJet(double value, int k) : SecondOrderJet(value) { v[k] = 1.0; }

  SecondOrderJet& operator+=(const SecondOrderJet& g) { a += g.a; v += g.v; h += g.h; return *this; }
  SecondOrderJet& operator-=(const SecondOrderJet& g) { a -= g.a; v -= g.v; h -= g.h; return *this; }
  SecondOrderJet& operator*=(const SecondOrderJet& g) { return *this = *this * g; }
  SecondOrderJet& operator/=(const SecondOrderJet& g) { return *this = *this / g; }
  SecondOrderJet& operator+=(double s) { a += s; return *this; }
  SecondOrderJet& operator-=(double s) { a -= s; return *this; }
  SecondOrderJet& operator*=(double s) { a *= s; v *= s; h *= s; return *this; }
  SecondOrderJet& operator/=(double s) { return *this *= (1.0 / s); }
};

namespace jet_internal {
// φ(f) given φ(a), φ'(a), φ''(a).
template <int N>
SecondOrderJet<N> Chain(const SecondOrderJet<N>& f, double value, double d1, double d2) {
  SecondOrderJet<N> r;
  r.a = value;
  r.v = d1 * f.v;
  r.h = d1 * f.h + d2 * (f.v * f.v.transpose());
  return r;
}
// φ(f, g) given φ and its first and second partial derivatives at (f.a, g.a).
template <int N>
SecondOrderJet<N> Chain(const SecondOrderJet<N>& f, const SecondOrderJet<N>& g, double value,
                        double df, double dg, double dff, double dfg, double dgg) {
  SecondOrderJet<N> r;
  r.a = value;
  r.v = df * f.v + dg * g.v;
  const typename SecondOrderJet<N>::Hessian cross = f.v * g.v.transpose();
  r.h = df * f.h + dg * g.h + dff * (f.v * f.v.transpose()) + dgg * (g.v * g.v.transpose()) +
        dfg * (cross + cross.transpose());
  return r;
}
template <int N>
SecondOrderJet<N> Chain(const SecondOrderJet<N>& f, const elementary::Unary& d) {
  return Chain(f, d.value, d.d1, d.d2);
}
template <int N>
SecondOrderJet<N> Chain(const SecondOrderJet<N>& f, const SecondOrderJet<N>& g, const elementary::Binary& d) {
  return Chain(f, g, d.value, d.da, d.db, d.daa, d.dab, d.dbb);
}
}  // namespace jet_internal

// ---- arithmetic -------------------------------------------------------------------------
template <int N> SecondOrderJet<N> operator+(const SecondOrderJet<N>& f) { return f; }
template <int N> SecondOrderJet<N> operator-(const SecondOrderJet<N>& f) {
  SecondOrderJet<N> r; r.a = -f.a; r.v = -f.v; r.h = -f.h; return r;
}
template <int N> SecondOrderJet<N> operator+(SecondOrderJet<N> f, const SecondOrderJet<N>& g) { return f += g; }
template <int N> SecondOrderJet<N> operator-(SecondOrderJet<N> f, const SecondOrderJet<N>& g) { return f -= g; }
template <int N> SecondOrderJet<N> operator+(SecondOrderJet<N> f, double s) { return f += s; }
template <int N> SecondOrderJet<N> operator+(double s, SecondOrderJet<N> f) { return f += s; }
template <int N> SecondOrderJet<N> operator-(SecondOrderJet<N> f, double s) { return f -= s; }
template <int N> SecondOrderJet<N> operator-(double s, const SecondOrderJet<N>& f) { return -f + s; }
template <int N> SecondOrderJet<N> operator*(SecondOrderJet<N> f, double s) { return f *= s; }
template <int N> SecondOrderJet<N> operator*(double s, SecondOrderJet<N> f) { return f *= s; }
template <int N> SecondOrderJet<N> operator/(SecondOrderJet<N> f, double s) { return f /= s; }

template <int N>
SecondOrderJet<N> operator*(const SecondOrderJet<N>& f, const SecondOrderJet<N>& g) {
  SecondOrderJet<N> r;
  r.a = f.a * g.a;
  r.v = f.a * g.v + g.a * f.v;
  const typename SecondOrderJet<N>::Hessian cross = f.v * g.v.transpose();
  r.h = f.a * g.h + g.a * f.h + cross + cross.transpose();
  return r;
}

// q = f/g, from f = q g: q_v = (f_v - q g_v)/g, q_h = (f_h - q g_h - q_v g_vᵀ - g_v q_vᵀ)/g.
template <int N>
SecondOrderJet<N> operator/(const SecondOrderJet<N>& f, const SecondOrderJet<N>& g) {
  SecondOrderJet<N> r;
  const double inv = 1.0 / g.a;
  r.a = f.a * inv;
  r.v = (f.v - r.a * g.v) * inv;
  const typename SecondOrderJet<N>::Hessian cross = r.v * g.v.transpose();
  r.h = (f.h - r.a * g.h - cross - cross.transpose()) * inv;
  return r;
}
template <int N> SecondOrderJet<N> operator/(double s, const SecondOrderJet<N>& g) {
  return jet_internal::Chain(g, elementary::Reciprocal(s, g.a));
}

// ---- comparisons (by value, as for ceres::Jet) --------------------------------------------
OCP_COMPARISONS_BY_VALUE(SecondOrderJet)

// ---- elementary functions (found by argument-dependent lookup from model code) ------------
OCP_ELEMENTARY_FUNCTIONS(SecondOrderJet, jet_internal)
template <int N> bool isfinite(const SecondOrderJet<N>& f) {
  return std::isfinite(f.a) && f.v.allFinite() && f.h.allFinite();
}

template <int N> std::ostream& operator<<(std::ostream& os, const SecondOrderJet<N>& f) {
  return os << "[" << f.a << " ; " << f.v.transpose() << "]";
}

}  // namespace ocp

// Lets model code hold SecondOrderJet in fixed-size Eigen vectors and matrices.
OCP_EIGEN_SCALAR_TRAITS(ocp::SecondOrderJet, 1 + N + N * N, 1 + N + N * N, 3 * (1 + N + N * N))
