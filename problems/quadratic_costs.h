// Diagonal quadratic tracking costs, written as templated models (so they serve every form):
//   stage:    ℓ(x, u) = ½ Δt [ Σ q_i (x_i - x̄_i)² + Σ r_j (u_j - ū_j)² ]
//   terminal: Φ(x)    = ½ Σ q_i (x_i - x̄_i)²
// They do not depend on θ (they accept it so that their dimensions match the dynamics).
#pragma once

#include <array>

namespace ocp::tasks {

template <int NX, int NU, int NP>
struct DiagonalQuadraticStageCost {
  static constexpr int kNx = NX, kNu = NU, kNp = NP;
  static constexpr bool kConstantHessian = true;  // quadratic: solvers compute ∇²ℓ once
  std::array<double, NX> q{};         // state weights
  std::array<double, NU> r{};         // control weights
  std::array<double, NX> x_ref{};     // state reference x̄
  std::array<double, NU> u_ref{};     // control reference ū
  double dt = 1.0;                    // stage duration Δt (makes the sum a quadrature of ∫ℓ dt)

  template <class T>
  T operator()(const T* x, const T* u, const T* /*p*/) const {
    T sum(0.0);
    for (int i = 0; i < NX; ++i) {
      const T e = x[i] - x_ref[i];
      sum += q[i] * e * e;
    }
    for (int j = 0; j < NU; ++j) {
      const T e = u[j] - u_ref[j];
      sum += r[j] * e * e;
    }
    return 0.5 * dt * sum;
  }
};

template <int NX, int NP>
struct DiagonalQuadraticTerminalCost {
  static constexpr int kNx = NX, kNp = NP;
  static constexpr bool kConstantHessian = true;
  std::array<double, NX> q{};      // state weights
  std::array<double, NX> x_ref{};  // target state x̄

  template <class T>
  T operator()(const T* x, const T* /*p*/) const {
    T sum(0.0);
    for (int i = 0; i < NX; ++i) {
      const T e = x[i] - x_ref[i];
      sum += q[i] * e * e;
    }
    return 0.5 * sum;
  }
};

// ℓ = 0: for tasks whose whole cost is terminal (minimum time, a Mayer cost).
template <int NX, int NU, int NP>
struct ZeroStageCost {
  static constexpr int kNx = NX, kNu = NU, kNp = NP;
  static constexpr bool kConstantHessian = true;
  template <class T>
  T operator()(const T*, const T*, const T*) const {
    return T(0.0);
  }
};

// Φ = 0: for tasks whose whole cost is a running cost.
template <int NX, int NP>
struct ZeroTerminalCost {
  static constexpr int kNx = NX, kNp = NP;
  static constexpr bool kConstantHessian = true;
  template <class T>
  T operator()(const T*, const T*) const {
    return T(0.0);
  }
};

}  // namespace ocp::tasks
