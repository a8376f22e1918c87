// Second derivatives by forward-over-reverse automatic differentiation: λ·∇²F at a few times
// the cost of the Jacobian, where SecondOrderJet<N> pays O(N²) per operation.
//
// How: the templated model runs once with TapedScalar<N>, whose operations compute forward-mode
// values (value + N-direction tangent, exactly what ceres::Jet<double, N> computes: the Jacobian
// comes out of this sweep) and record each operation on a HessianTape<N>. A reverse sweep then
// propagates the adjoint of s = Σ_i λ_i F_i backwards in the same value-plus-tangent arithmetic:
// the adjoint of input j is ∂s/∂z_j, and its tangent is the j-th row of ∇²s = Σ_i λ_i ∇²F_i.
// Cost: one forward Jet sweep plus one reverse sweep of ~2× its flops, for any number of outputs;
// the dense Hessians of the individual outputs are never formed. With few directions
// (kOuterProductMaxDirections) a scalar reverse sweep and an outer product of forward tangents
// per nonlinear node are cheaper (ReverseHessian).
//
// Each operation is stored as its kind, its operands and its local first and second partial
// derivatives (scalars): the reverse sweep needs nothing else but the operands' tangents.
// The tape's buffers grow to the largest model recorded on them and are then reused, so a
// thread that keeps one tape (see ThreadTape) allocates nothing after its first evaluation.
// A tape is not thread-safe; a scalar refers to the tape it was recorded on.
//
// Constants (doubles, T(c), or inputs that are not differentiated) carry no tape entry: an
// operation between constants is plain double arithmetic. A scalar is an affine image of a node
// (see TapedScalar), so scaling by or adding a constant records nothing, and a linear combination
// of two scalars is one node.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "ocp/derivative_scalar_support.h"
#include "ocp/elementary_derivatives.h"

// The recording operations are small and run once per model operation: forced inline, the
// model's arithmetic and its recording fuse (measured on the cart-pole's RK4 step, 5 directions:
// recording 0.62 → 0.39 µs; the compiler's heuristics left them as calls). Off under the
// sanitizers (derivative_scalar_support.h).
#if (defined(__GNUC__) || defined(__clang__)) && !defined(OCP_NO_FORCED_INLINE)
#define OCP_TAPE_INLINE inline __attribute__((always_inline))
#else
#define OCP_TAPE_INLINE inline
#endif

namespace ocp {

template <int N>
class HessianTape;

// Up to this many directions HessianTape::ReverseHessian sums outer products of the forward
// tangents instead of running the reverse tangent sweep. Measured by bench/derivatives_benchmark
// with the outer products at every N ≤ 9, against the tangent sweep: 0.74–0.88× at N = 4–5
// (the cart-pole's RK4 step with θ fixed 0.93 → 0.75 µs, the acrobot's 1.64 → 1.42), mixed at
// N = 6 (0.93–1.36×), mostly slower above (cart-pole with θ, N = 8: 1.52 → 1.89 µs).
constexpr int kOuterProductMaxDirections = 5;

// The scalar type model code is evaluated with: the value a and, if index >= 0, the affine image
// scale · node + (a − scale · node value) of a tape node. Keeping the scale (and the offset, in
// a) outside the tape means that multiplying by or adding a constant records nothing, and
// x + h·k (the integrators' staple) is one node. index < 0: a constant.
template <int N>
struct TapedScalar {
  double a = 0.0;                  // value
  double scale = 1.0;              // ∂(this)/∂(node), when recorded
  int index = -1;                  // node on the tape, or -1 for a constant
  HessianTape<N>* tape = nullptr;  // the tape it was recorded on (null for a constant)

  TapedScalar() = default;
  // A constant: implicit, so that `T(2.0)`, `2.0 * x` and `x + 1` work in model code.
  TapedScalar(double value) : a(value) {}  // NOLINT

  TapedScalar& operator+=(const TapedScalar& g) { return *this = *this + g; }
  TapedScalar& operator-=(const TapedScalar& g) { return *this = *this - g; }
  TapedScalar& operator*=(const TapedScalar& g) { return *this = *this * g; }
  TapedScalar& operator/=(const TapedScalar& g) { return *this = *this / g; }
};

template <int N>
class HessianTape {
 public:
  using Tangent = Eigen::Matrix<double, N, 1>;
  using Hessian = Eigen::Matrix<double, N, N>;
  using TangentMap = Eigen::Map<Tangent>;
  using ConstTangentMap = Eigen::Map<const Tangent>;

  // Forgets every node (keeps the buffers).
  void Clear() {
    size_ = 0;
    binary_size_ = 0;
    inputs_.clear();
  }
  int size() const { return size_; }

  // An input with the given value, seeded in direction `direction` ∈ [0, N).
  TapedScalar<N> Input(double value, int direction) {
    TapedScalar<N> s = Push(Node{kInput, direction, -1, 0, 0, 0}, value);
    inputs_.push_back(s.index);
    WritableTangent(s.index).setZero();
    WritableTangent(s.index)[direction] = 1.0;
    return s;
  }

  // An input with the given value and a zero tangent: recorded, so that the reverse sweep gives
  // its gradient and Hessian row (∂²s/∂z_j∂ over the N seeded directions), but not a direction.
  TapedScalar<N> Input(double value) {
    TapedScalar<N> s = Push(Node{kInput, -1, -1, 0, 0, 0}, value);
    inputs_.push_back(s.index);
    WritableTangent(s.index).setZero();
    return s;
  }

  // Forward result of a recorded node: its tangent (scale it by the scalar's scale).
  OCP_TAPE_INLINE ConstTangentMap TangentOf(int index) const {
    return ConstTangentMap(tangents_.data() + std::size_t(index) * N);
  }

  // Reverse sweep for s = Σ_i weights[i] · outputs[i]. Afterwards, for an input node j,
  // Gradient(j) = ∂s/∂z_j and HessianRow(j) = ∂²s/∂z_j∂z (row j of ∇²s over the N directions).
  void Reverse(const TapedScalar<N>* outputs, const double* weights, int count) {
    const std::size_t n = static_cast<std::size_t>(size_);
    // Grow with the forward buffers, then stay (ReverseScalar grows only the values).
    if (adjoint_values_.size() < nodes_.size()) adjoint_values_.resize(nodes_.size());
    if (adjoint_tangents_.size() < tangents_.size()) adjoint_tangents_.resize(tangents_.size());
    std::fill(adjoint_values_.begin(), adjoint_values_.begin() + n, 0.0);
    std::fill(adjoint_tangents_.begin(), adjoint_tangents_.begin() + n * N, 0.0);
    for (int i = 0; i < count; ++i) {
      if (outputs[i].index >= 0) adjoint_values_[outputs[i].index] += weights[i] * outputs[i].scale;
    }
    // The adjoint of node c is (ca, cv): ∂s/∂c and its tangent. Each node passes on
    // ca · ∂c/∂a and the tangent of that product, ∂c/∂a · cv + ca · (∂²c/∂a∂a ȧ + ∂²c/∂a∂b ḃ).
    for (std::size_t c = n; c-- > 0;) {
      const Node& node = nodes_[c];
      const double ca = adjoint_values_[c];
      const ConstTangentMap cv(adjoint_tangents_.data() + c * N);
      switch (node.kind) {
        case kInput:  // nothing flows further back
          break;
        case kLinear:  // c = α a + β b
          adjoint_values_[node.a] += node.d1 * ca;
          AdjointTangent(node.a) += node.d1 * cv;
          adjoint_values_[node.b] += node.d2 * ca;
          AdjointTangent(node.b) += node.d2 * cv;
          break;
        case kMul: {  // c = (α a + ·)(β b + ·): ∂c/∂a = d1, ∂c/∂b = d2, ∂²c/∂a∂b = d3
          adjoint_values_[node.a] += ca * node.d1;
          adjoint_values_[node.b] += ca * node.d2;
          const double cross = ca * node.d3;
          AdjointTangent(node.a) += node.d1 * cv + cross * TangentOf(node.b);
          AdjointTangent(node.b) += node.d2 * cv + cross * TangentOf(node.a);
          break;
        }
        case kUnary:  // ∂c/∂a = d1, ∂²c/∂a² = d2
          adjoint_values_[node.a] += ca * node.d1;
          AdjointTangent(node.a) += node.d1 * cv + (ca * node.d2) * TangentOf(node.a);
          break;
        case kBinary: {  // five partials from binary_partials_[d1]
          const double* d = &binary_partials_[std::size_t(node.d1)];  // da, db, daa, dab, dbb
          adjoint_values_[node.a] += ca * d[0];
          adjoint_values_[node.b] += ca * d[1];
          const ConstTangentMap ta = TangentOf(node.a), tb = TangentOf(node.b);
          AdjointTangent(node.a) += d[0] * cv + (ca * d[2]) * ta + (ca * d[3]) * tb;
          AdjointTangent(node.b) += d[1] * cv + (ca * d[3]) * ta + (ca * d[4]) * tb;
          break;
        }
      }
    }
  }
  // ∇²s over the N directions for s = Σ_i weights[i] · outputs[i], exactly symmetric; afterwards
  // Gradient(j) = ∂s/∂z_j as after Reverse. Up to kOuterProductMaxDirections directions the
  // Hessian is summed over the nonlinear nodes instead, from a scalar reverse sweep and the
  // forward tangents: ∇²s = Σ_c ∂s/∂c · Σ_ab ∂²c/∂a∂b ∇a ∇bᵀ, O(N²) per nonlinear node where
  // the reverse tangent sweep costs O(N) per node, linear ones included.
  void ReverseHessian(const TapedScalar<N>* outputs, const double* weights, int count, Hessian& hessian) {
    if constexpr (N <= kOuterProductMaxDirections) {
      ReverseScalar(outputs, weights, count, hessian);
      hessian = (hessian + hessian.transpose()).eval();  // the sum holds each symmetric pair once
    } else {
      Reverse(outputs, weights, count);
      hessian.setZero();
      for (int index : inputs_)
        if (nodes_[index].a >= 0) hessian.row(nodes_[index].a) = HessianRow(index).transpose();
      hessian = (0.5 * (hessian + hessian.transpose())).eval();  // rows agree to round-off
    }
  }
  double Gradient(int input_index) const { return adjoint_values_[input_index]; }
  ConstTangentMap HessianRow(int input_index) const {
    return ConstTangentMap(adjoint_tangents_.data() + std::size_t(input_index) * N);
  }

  // ---- recording (called by the operators below; operands are recorded scalars) -------------
  // c = α f + β g, as one node on f's and g's nodes.
  OCP_TAPE_INLINE TapedScalar<N> Linear(const TapedScalar<N>& f, double alpha, const TapedScalar<N>& g, double beta,
                                        double value) {
    const double da = alpha * f.scale, db = beta * g.scale;
    TapedScalar<N> c = Push(Node{kLinear, f.index, g.index, da, db, 0}, value);
    WritableTangent(c.index) = da * TangentOf(f.index) + db * TangentOf(g.index);
    return c;
  }
  // c = f g.
  OCP_TAPE_INLINE TapedScalar<N> Mul(const TapedScalar<N>& f, const TapedScalar<N>& g) {
    const double da = f.scale * g.a, db = g.scale * f.a;
    TapedScalar<N> c = Push(Node{kMul, f.index, g.index, da, db, f.scale * g.scale}, f.a * g.a);
    WritableTangent(c.index) = da * TangentOf(f.index) + db * TangentOf(g.index);
    return c;
  }
  // c = φ(f) given φ(f), φ'(f), φ''(f).
  OCP_TAPE_INLINE TapedScalar<N> Unary(const TapedScalar<N>& f, double value, double d1, double d2) {
    const double da = d1 * f.scale;
    TapedScalar<N> c = Push(Node{kUnary, f.index, -1, da, d2 * f.scale * f.scale, 0}, value);
    WritableTangent(c.index) = da * TangentOf(f.index);
    return c;
  }
  // c = φ(f, g) given φ and its partials with respect to f and g.
  OCP_TAPE_INLINE TapedScalar<N> Binary(const TapedScalar<N>& f, const TapedScalar<N>& g, double value, double df,
                                        double dg, double dff, double dfg, double dgg) {
    const double sf = f.scale, sg = g.scale;
    const std::size_t slot = binary_size_;
    if (binary_size_ + 5 > binary_partials_.size()) binary_partials_.resize(std::max<std::size_t>(64, 2 * binary_partials_.size()));
    double* d = &binary_partials_[slot];
    d[0] = df * sf;
    d[1] = dg * sg;
    d[2] = dff * sf * sf;
    d[3] = dfg * sf * sg;
    d[4] = dgg * sg * sg;
    binary_size_ += 5;
    TapedScalar<N> c = Push(Node{kBinary, f.index, g.index, static_cast<double>(slot), 0, 0}, value);
    WritableTangent(c.index) = d[0] * TangentOf(f.index) + d[1] * TangentOf(g.index);
    return c;
  }

 private:
  enum Kind : int { kInput, kLinear, kMul, kUnary, kBinary };

  // ReverseHessian's outer-product form: half of ∇²s in half_hessian (∇²s = H + Hᵀ).
  void ReverseScalar(const TapedScalar<N>* outputs, const double* weights, int count, Hessian& half_hessian) {
    const std::size_t n = static_cast<std::size_t>(size_);
    if (adjoint_values_.size() < nodes_.size()) adjoint_values_.resize(nodes_.size());
    std::fill(adjoint_values_.begin(), adjoint_values_.begin() + n, 0.0);
    for (int i = 0; i < count; ++i) {
      if (outputs[i].index >= 0) adjoint_values_[outputs[i].index] += weights[i] * outputs[i].scale;
    }
    Hessian h = Hessian::Zero();
    for (std::size_t c = n; c-- > 0;) {
      const Node& node = nodes_[c];
      const double ca = adjoint_values_[c];
      switch (node.kind) {
        case kInput:
          break;
        case kLinear:
          adjoint_values_[node.a] += ca * node.d1;
          adjoint_values_[node.b] += ca * node.d2;
          break;
        case kMul:  // ∂²c/∂a∂b = d3: the pair ∇a ∇bᵀ + ∇b ∇aᵀ, half of it here
          adjoint_values_[node.a] += ca * node.d1;
          adjoint_values_[node.b] += ca * node.d2;
          h.noalias() += ((ca * node.d3) * TangentOf(node.a)) * TangentOf(node.b).transpose();
          break;
        case kUnary:
          adjoint_values_[node.a] += ca * node.d1;
          h.noalias() += ((0.5 * ca * node.d2) * TangentOf(node.a)) * TangentOf(node.a).transpose();
          break;
        case kBinary: {
          const double* d = &binary_partials_[std::size_t(node.d1)];  // da, db, daa, dab, dbb
          adjoint_values_[node.a] += ca * d[0];
          adjoint_values_[node.b] += ca * d[1];
          const ConstTangentMap ta = TangentOf(node.a), tb = TangentOf(node.b);
          h.noalias() += ((0.5 * ca * d[2]) * ta + (ca * d[3]) * tb) * ta.transpose();
          h.noalias() += ((0.5 * ca * d[4]) * tb) * tb.transpose();
          break;
        }
      }
    }
    half_hessian = h;
  }
  struct Node {
    Kind kind;
    int a, b;            // operand nodes (kInput: a = its direction)
    double d1, d2, d3;   // local partials (kBinary: d1 = its slot in binary_partials_)
  };

  OCP_TAPE_INLINE TapedScalar<N> Push(const Node& node, double value) {
    if (size_ == static_cast<int>(nodes_.size())) Grow();
    TapedScalar<N> s;
    s.a = value;
    s.index = size_++;
    s.tape = this;
    nodes_[s.index] = node;
    return s;
  }
  // Doubles the buffers (the only allocation: a thread's first evaluations of its largest model).
  void Grow() {
    const std::size_t capacity = std::max<std::size_t>(256, 2 * nodes_.size());
    nodes_.resize(capacity);
    tangents_.resize(capacity * N);
  }
  OCP_TAPE_INLINE TangentMap WritableTangent(int index) { return TangentMap(tangents_.data() + std::size_t(index) * N); }
  OCP_TAPE_INLINE TangentMap AdjointTangent(int index) { return TangentMap(adjoint_tangents_.data() + std::size_t(index) * N); }

  int size_ = 0;                                           // nodes recorded (buffers hold more)
  std::size_t binary_size_ = 0;                            // partials used in binary_partials_
  std::vector<Node> nodes_;
  std::vector<double> tangents_;                           // forward sweep: N tangents per node (values live in the scalars)
  std::vector<double> binary_partials_;                    // five partials per kBinary node
  std::vector<double> adjoint_values_, adjoint_tangents_;  // reverse sweep
  std::vector<int> inputs_;                                // the input nodes, in recording order
};

// One tape per thread and width, reused across evaluations (models are shared between threads).
template <int N>
HessianTape<N>& ThreadTape() {
  thread_local HessianTape<N> tape;
  return tape;
}

namespace tape_internal {
// φ(f) for a scalar with φ(a), φ'(a), φ''(a) given.
template <int N>
OCP_TAPE_INLINE TapedScalar<N> Chain(const TapedScalar<N>& f, double value, double d1, double d2) {
  return f.index < 0 ? TapedScalar<N>(value) : f.tape->Unary(f, value, d1, d2);
}
// φ(f, g) with its partials; falls back to the unary form when one side is constant.
template <int N>
OCP_TAPE_INLINE TapedScalar<N> Chain(const TapedScalar<N>& f, const TapedScalar<N>& g, double value, double df, double dg,
                     double dff, double dfg, double dgg) {
  if (f.index < 0 && g.index < 0) return TapedScalar<N>(value);
  if (g.index < 0) return f.tape->Unary(f, value, df, dff);
  if (f.index < 0) return g.tape->Unary(g, value, dg, dgg);
  return f.tape->Binary(f, g, value, df, dg, dff, dfg, dgg);
}
template <int N>
OCP_TAPE_INLINE TapedScalar<N> Chain(const TapedScalar<N>& f, const elementary::Unary& d) {
  return Chain(f, d.value, d.d1, d.d2);
}
template <int N>
OCP_TAPE_INLINE TapedScalar<N> Chain(const TapedScalar<N>& f, const TapedScalar<N>& g, const elementary::Binary& d) {
  return Chain(f, g, d.value, d.da, d.db, d.daa, d.dab, d.dbb);
}
// α f + β g for two recorded scalars (one node, or none if they share one).
template <int N>
OCP_TAPE_INLINE TapedScalar<N> Combine(const TapedScalar<N>& f, double alpha, const TapedScalar<N>& g, double beta) {
  const double value = alpha * f.a + beta * g.a;
  if (f.index == g.index) {
    const double scale = alpha * f.scale + beta * g.scale;
    if (scale == 0.0) return TapedScalar<N>(value);
    TapedScalar<N> c = f;
    c.a = value;
    c.scale = scale;
    return c;
  }
  return f.tape->Linear(f, alpha, g, beta, value);
}
// α f + k without a node.
template <int N>
OCP_TAPE_INLINE TapedScalar<N> Affine(TapedScalar<N> f, double alpha, double k) {
  f.a = alpha * f.a + k;
  f.scale *= alpha;
  if (alpha == 0.0) return TapedScalar<N>(f.a);
  return f;
}
}  // namespace tape_internal

// ---- arithmetic -------------------------------------------------------------------------------
template <int N> OCP_TAPE_INLINE TapedScalar<N> operator+(const TapedScalar<N>& f) { return f; }
template <int N> OCP_TAPE_INLINE TapedScalar<N> operator-(const TapedScalar<N>& f) { return tape_internal::Affine(f, -1.0, 0.0); }
template <int N> OCP_TAPE_INLINE TapedScalar<N> operator+(const TapedScalar<N>& f, const TapedScalar<N>& g) {
  if (f.index < 0 && g.index < 0) return TapedScalar<N>(f.a + g.a);
  if (g.index < 0) return tape_internal::Affine(f, 1.0, g.a);
  if (f.index < 0) return tape_internal::Affine(g, 1.0, f.a);
  return tape_internal::Combine(f, 1.0, g, 1.0);
}
template <int N> OCP_TAPE_INLINE TapedScalar<N> operator-(const TapedScalar<N>& f, const TapedScalar<N>& g) {
  if (f.index < 0 && g.index < 0) return TapedScalar<N>(f.a - g.a);
  if (g.index < 0) return tape_internal::Affine(f, 1.0, -g.a);
  if (f.index < 0) return tape_internal::Affine(g, -1.0, f.a);
  return tape_internal::Combine(f, 1.0, g, -1.0);
}
template <int N> OCP_TAPE_INLINE TapedScalar<N> operator*(const TapedScalar<N>& f, const TapedScalar<N>& g) {
  if (f.index < 0 && g.index < 0) return TapedScalar<N>(f.a * g.a);
  if (g.index < 0) return tape_internal::Affine(f, g.a, 0.0);
  if (f.index < 0) return tape_internal::Affine(g, f.a, 0.0);
  return f.tape->Mul(f, g);
}
template <int N> OCP_TAPE_INLINE TapedScalar<N> operator/(const TapedScalar<N>& f, const TapedScalar<N>& g) {
  if (g.index < 0) {
    return f.index < 0 ? TapedScalar<N>(f.a / g.a) : tape_internal::Affine(f, 1.0 / g.a, 0.0);
  }
  return tape_internal::Chain(f, g, elementary::Divide(f.a, g.a));
}
// Mixed with double (the model writes `2.0 * x`, `x - 1`): through the implicit constant.
template <int N> OCP_TAPE_INLINE TapedScalar<N> operator+(const TapedScalar<N>& f, double s) { return f + TapedScalar<N>(s); }
template <int N> OCP_TAPE_INLINE TapedScalar<N> operator+(double s, const TapedScalar<N>& f) { return TapedScalar<N>(s) + f; }
template <int N> OCP_TAPE_INLINE TapedScalar<N> operator-(const TapedScalar<N>& f, double s) { return f - TapedScalar<N>(s); }
template <int N> OCP_TAPE_INLINE TapedScalar<N> operator-(double s, const TapedScalar<N>& f) { return TapedScalar<N>(s) - f; }
template <int N> OCP_TAPE_INLINE TapedScalar<N> operator*(const TapedScalar<N>& f, double s) { return f * TapedScalar<N>(s); }
template <int N> OCP_TAPE_INLINE TapedScalar<N> operator*(double s, const TapedScalar<N>& f) { return TapedScalar<N>(s) * f; }
template <int N> OCP_TAPE_INLINE TapedScalar<N> operator/(const TapedScalar<N>& f, double s) { return f / TapedScalar<N>(s); }
template <int N> OCP_TAPE_INLINE TapedScalar<N> operator/(double s, const TapedScalar<N>& f) { return TapedScalar<N>(s) / f; }

// ---- comparisons (by value, as for ceres::Jet) ------------------------------------------------
OCP_COMPARISONS_BY_VALUE(TapedScalar)

// ---- elementary functions (the set SecondOrderJet has; found by argument-dependent lookup) -----
OCP_ELEMENTARY_FUNCTIONS(TapedScalar, tape_internal)
template <int N> bool isfinite(const TapedScalar<N>& f) { return std::isfinite(f.a); }

}  // namespace ocp

// Lets model code hold TapedScalar in fixed-size Eigen vectors and matrices.
OCP_EIGEN_SCALAR_TRAITS(ocp::TapedScalar, 2, 3 * N, 5 * N)
