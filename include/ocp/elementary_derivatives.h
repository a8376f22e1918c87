// Values with first and second derivatives of the elementary functions at a point: the one table
// that both second-order scalar types (SecondOrderJet and TapedScalar) chain through, so a
// formula is written, and checked, once (second_order_jet_test compares them with differences).
#pragma once

#include <cmath>

namespace ocp::elementary {

// φ(a), φ'(a), φ''(a).
struct Unary {
  double value, d1, d2;
};
// φ(a, b) and its partials.
struct Binary {
  double value, da, db, daa, dab, dbb;
};

inline Unary Sin(double a) {
  const double s = std::sin(a);
  return {s, std::cos(a), -s};
}
inline Unary Cos(double a) {
  const double c = std::cos(a);
  return {c, -std::sin(a), -c};
}
inline Unary Tan(double a) {
  const double t = std::tan(a), d = 1.0 + t * t;
  return {t, d, 2.0 * t * d};
}
inline Unary Asin(double a) {
  const double w = 1.0 - a * a, d = 1.0 / std::sqrt(w);
  return {std::asin(a), d, a * d / w};
}
inline Unary Acos(double a) {
  const double w = 1.0 - a * a, d = 1.0 / std::sqrt(w);
  return {std::acos(a), -d, -a * d / w};
}
inline Unary Atan(double a) {
  const double d = 1.0 / (1.0 + a * a);
  return {std::atan(a), d, -2.0 * a * d * d};
}
inline Unary Sinh(double a) {
  const double s = std::sinh(a);
  return {s, std::cosh(a), s};
}
inline Unary Cosh(double a) {
  const double c = std::cosh(a);
  return {c, std::sinh(a), c};
}
inline Unary Tanh(double a) {
  const double t = std::tanh(a), d = 1.0 - t * t;
  return {t, d, -2.0 * t * d};
}
inline Unary Exp(double a) {
  const double e = std::exp(a);
  return {e, e, e};
}
inline Unary Log(double a) {
  const double inv = 1.0 / a;
  return {std::log(a), inv, -inv * inv};
}
inline Unary Sqrt(double a) {
  const double s = std::sqrt(a);
  return {s, 0.5 / s, -0.25 / (s * a)};
}
// a^b for a constant exponent b.
inline Unary PowExponent(double a, double b) {
  return {std::pow(a, b), b * std::pow(a, b - 1.0), b * (b - 1.0) * std::pow(a, b - 2.0)};
}
// base^g for a constant base.
inline Unary PowBase(double base, double g) {
  const double value = std::pow(base, g), l = std::log(base);
  return {value, value * l, value * l * l};
}
// s / g for a constant s.
inline Unary Reciprocal(double s, double g) {
  const double inv = 1.0 / g;
  return {s * inv, -s * inv * inv, 2.0 * s * inv * inv * inv};
}
// f / g: ∂f = 1/g, ∂g = -q/g, ∂ff = 0, ∂fg = -1/g², ∂gg = 2q/g².
inline Binary Divide(double f, double g) {
  const double inv = 1.0 / g, q = f * inv;
  return {q, inv, -q * inv, 0.0, -inv * inv, 2.0 * q * inv * inv};
}
// f^g with f > 0: ∂f = g f^(g-1), ∂g = f^g ln f, ∂ff = g(g-1) f^(g-2), ∂fg = f^(g-1)(1 + g ln f),
// ∂gg = f^g ln² f.
inline Binary Pow(double f, double g) {
  const double value = std::pow(f, g), l = std::log(f), fg1 = std::pow(f, g - 1.0);
  return {value, g * fg1, value * l, g * (g - 1.0) * std::pow(f, g - 2.0), fg1 * (1.0 + g * l), value * l * l};
}
inline Binary Atan2(double y, double x) {
  const double r2 = x * x + y * y, inv2 = 1.0 / (r2 * r2);
  return {std::atan2(y, x), x / r2, -y / r2, -2.0 * x * y * inv2, (y * y - x * x) * inv2, 2.0 * x * y * inv2};
}
inline Binary Hypot(double x, double y) {
  const double r = std::hypot(x, y), r3 = r * r * r;
  return {r, x / r, y / r, y * y / r3, -x * y / r3, x * x / r3};
}

}  // namespace ocp::elementary

// The elementary functions of a second-order scalar type S<N> from the table above, given
// Chain(f, Unary) and Chain(f, g, Binary) in namespace NS (found by argument-dependent lookup).
#define OCP_ELEMENTARY_FUNCTIONS(S, NS)                                                                          \
  template <int N> S<N> sin(const S<N>& f) { return NS::Chain(f, ::ocp::elementary::Sin(f.a)); }                 \
  template <int N> S<N> cos(const S<N>& f) { return NS::Chain(f, ::ocp::elementary::Cos(f.a)); }                 \
  template <int N> S<N> tan(const S<N>& f) { return NS::Chain(f, ::ocp::elementary::Tan(f.a)); }                 \
  template <int N> S<N> asin(const S<N>& f) { return NS::Chain(f, ::ocp::elementary::Asin(f.a)); }               \
  template <int N> S<N> acos(const S<N>& f) { return NS::Chain(f, ::ocp::elementary::Acos(f.a)); }               \
  template <int N> S<N> atan(const S<N>& f) { return NS::Chain(f, ::ocp::elementary::Atan(f.a)); }               \
  template <int N> S<N> sinh(const S<N>& f) { return NS::Chain(f, ::ocp::elementary::Sinh(f.a)); }               \
  template <int N> S<N> cosh(const S<N>& f) { return NS::Chain(f, ::ocp::elementary::Cosh(f.a)); }               \
  template <int N> S<N> tanh(const S<N>& f) { return NS::Chain(f, ::ocp::elementary::Tanh(f.a)); }               \
  template <int N> S<N> exp(const S<N>& f) { return NS::Chain(f, ::ocp::elementary::Exp(f.a)); }                 \
  template <int N> S<N> log(const S<N>& f) { return NS::Chain(f, ::ocp::elementary::Log(f.a)); }                 \
  template <int N> S<N> sqrt(const S<N>& f) { return NS::Chain(f, ::ocp::elementary::Sqrt(f.a)); }               \
  template <int N> S<N> abs(const S<N>& f) { return f.a < 0.0 ? -f : f; }                                       \
  template <int N> S<N> fabs(const S<N>& f) { return abs(f); }                                                  \
  template <int N> S<N> pow(const S<N>& f, double b) { return NS::Chain(f, ::ocp::elementary::PowExponent(f.a, b)); } \
  template <int N> S<N> pow(double base, const S<N>& g) { return NS::Chain(g, ::ocp::elementary::PowBase(base, g.a)); } \
  template <int N> S<N> pow(const S<N>& f, const S<N>& g) { return NS::Chain(f, g, ::ocp::elementary::Pow(f.a, g.a)); } \
  template <int N> S<N> atan2(const S<N>& y, const S<N>& x) { return NS::Chain(y, x, ::ocp::elementary::Atan2(y.a, x.a)); } \
  template <int N> S<N> hypot(const S<N>& x, const S<N>& y) { return NS::Chain(x, y, ::ocp::elementary::Hypot(x.a, y.a)); } \
  template <int N> S<N> fmax(const S<N>& f, const S<N>& g) { return f.a < g.a ? g : f; }                      \
  template <int N> S<N> fmin(const S<N>& f, const S<N>& g) { return g.a < f.a ? g : f; }
