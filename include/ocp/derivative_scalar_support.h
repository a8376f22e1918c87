// What every derivative scalar type S<N> of ocpbench (SecondOrderJet, TapedScalar) needs besides
// its arithmetic, written once: comparisons by value (as for ceres::Jet, so model code may
// branch), the Eigen traits that let model code hold it in fixed-size Eigen types, and the
// switch that turns the kernels' forced inlining off.
#pragma once

#include <Eigen/Core>
#include <limits>

// The derivative kernels force inlining for speed (OCP_TAPE_INLINE in hessian_tape.h,
// OCP_AUTODIFF_FLATTEN in autodiff.h). Not under the sanitizers: their instrumented code is what
// gets inlined, and a sanitizer build compiles several times slower for no gain (measured,
// problems/cartpole.cpp under ASan + UBSan at -O1 -g: 128 s against 32 s). Define
// OCP_NO_FORCED_INLINE to turn it off elsewhere.
#if !defined(OCP_NO_FORCED_INLINE)
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define OCP_NO_FORCED_INLINE 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define OCP_NO_FORCED_INLINE 1
#endif
#endif
#endif

// Comparisons of S<N> with S<N> and with double, by the value member `a`.
#define OCP_COMPARISON_BY_VALUE(S, op)                                                   \
  template <int N> bool operator op(const S<N>& f, const S<N>& g) { return f.a op g.a; } \
  template <int N> bool operator op(const S<N>& f, double s) { return f.a op s; }       \
  template <int N> bool operator op(double s, const S<N>& g) { return s op g.a; }
#define OCP_COMPARISONS_BY_VALUE(S) \
  OCP_COMPARISON_BY_VALUE(S, <)     \
  OCP_COMPARISON_BY_VALUE(S, <=)    \
  OCP_COMPARISON_BY_VALUE(S, >)     \
  OCP_COMPARISON_BY_VALUE(S, >=)    \
  OCP_COMPARISON_BY_VALUE(S, ==)    \
  OCP_COMPARISON_BY_VALUE(S, !=)

// Eigen::NumTraits and the mixed-with-double ScalarBinaryOpTraits for the fully qualified type
// template S, with Eigen's cost estimates per operation (used when Eigen decides on lazy products).
#define OCP_EIGEN_SCALAR_TRAITS(S, READ_COST, ADD_COST, MUL_COST)                                          \
  namespace Eigen {                                                                                        \
  template <int N>                                                                                         \
  struct NumTraits<S<N>> : GenericNumTraits<S<N>> {                                                        \
    using Real = S<N>;                                                                                     \
    using NonInteger = S<N>;                                                                               \
    using Nested = S<N>;                                                                                   \
    using Literal = double;                                                                                \
    enum {                                                                                                 \
      IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1,                               \
      ReadCost = READ_COST, AddCost = ADD_COST, MulCost = MUL_COST                                         \
    };                                                                                                     \
    static Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }                        \
    static Real dummy_precision() { return Real(1e-12); }                                                  \
    static Real highest() { return Real(std::numeric_limits<double>::max()); }                            \
    static Real lowest() { return Real(std::numeric_limits<double>::lowest()); }                          \
    static int digits10() { return NumTraits<double>::digits10(); }                                        \
  };                                                                                                       \
  template <int N, typename BinaryOp>                                                                      \
  struct ScalarBinaryOpTraits<S<N>, double, BinaryOp> {                                                    \
    using ReturnType = S<N>;                                                                               \
  };                                                                                                       \
  template <int N, typename BinaryOp>                                                                      \
  struct ScalarBinaryOpTraits<double, S<N>, BinaryOp> {                                                    \
    using ReturnType = S<N>;                                                                               \
  };                                                                                                       \
  }  // namespace Eigen
