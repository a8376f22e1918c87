// Named one-step integrators that turn a continuous model ẋ = f(x,u;θ) into the discrete map
// x⁺ = F(x,u;θ) that every form (shooting, transcription, least squares) sees.
#pragma once

#include <array>
#include <string>

namespace ocp {

// The integration rule of a discretised continuous model.
enum class Integrator {
  kExplicitEuler,  // x⁺ = x + Δt f(x,u)            (first order; cheapest)
  kRK4,            // classical fourth-order Runge–Kutta with u held over the step (zero-order hold)
};

// "euler" or "rk4" (as accepted by ParseIntegrator).
std::string IntegratorName(Integrator integrator);
// Inverse of IntegratorName; throws InvalidProblemError("integrator", ...) on any other name.
Integrator ParseIntegrator(const std::string& name);
// Throws InvalidProblemError("integrator", ...) if the value is not one of the enumerators
// (e.g. an integer cast from a configuration file).
void ValidateIntegrator(Integrator integrator);

// One step of `integrator` with step dt on the continuous model `f`, templated on the scalar.
// Model is a continuous model: kNx, kNu, kNp and operator()(x, u, p, xdot).
template <class Model, class T>
void IntegrateStep(const Model& f, Integrator integrator, double dt, const T* x, const T* u,
                   const T* p, T* x_next) {
  constexpr int nx = Model::kNx;
  std::array<T, nx> k1;
  f(x, u, p, k1.data());
  if (integrator == Integrator::kExplicitEuler) {
    for (int i = 0; i < nx; ++i) x_next[i] = x[i] + dt * k1[i];
    return;
  }
  // RK4: k2 = f(x + dt/2 k1), k3 = f(x + dt/2 k2), k4 = f(x + dt k3),
  //      x⁺ = x + dt/6 (k1 + 2 k2 + 2 k3 + k4).
  const double half_dt = 0.5 * dt;
  std::array<T, nx> k2, k3, k4, xs;
  for (int i = 0; i < nx; ++i) xs[i] = x[i] + half_dt * k1[i];
  f(xs.data(), u, p, k2.data());
  for (int i = 0; i < nx; ++i) xs[i] = x[i] + half_dt * k2[i];
  f(xs.data(), u, p, k3.data());
  for (int i = 0; i < nx; ++i) xs[i] = x[i] + dt * k3[i];
  f(xs.data(), u, p, k4.data());
  const double sixth_dt = dt / 6.0;
  for (int i = 0; i < nx; ++i) x_next[i] = x[i] + sixth_dt * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

// ∫_0^dt ℓ(x(s), u; θ) ds over one step of `integrator` from x, u held: exactly the value the
// integrator would give a cost carried as an extra state q̇ = ℓ (Euler: dt ℓ(x); RK4:
// dt/6 (ℓ1 + 2 ℓ2 + 2 ℓ3 + ℓ4) at the RK4 nodes of IntegrateStep), so the cost is as accurate as the
// state (RK4: O(dt⁴) over a horizon) without the extra state. The fourth node needs only k3, so
// this costs three model calls, not four. Running is a stage cost: kNx, kNu, kNp and
// operator()(x, u, p) returning ℓ per unit time.
template <class Model, class Running, class T>
T IntegrateRunningCost(const Model& f, const Running& running, Integrator integrator, double dt, const T* x,
                       const T* u, const T* p) {
  constexpr int nx = Model::kNx;
  if (integrator == Integrator::kExplicitEuler) return dt * running(x, u, p);
  const double half_dt = 0.5 * dt;
  std::array<T, nx> k, xs;
  T weighted_sum = running(x, u, p);
  f(x, u, p, k.data());
  for (int i = 0; i < nx; ++i) xs[i] = x[i] + half_dt * k[i];
  weighted_sum += 2.0 * running(xs.data(), u, p);
  f(xs.data(), u, p, k.data());
  for (int i = 0; i < nx; ++i) xs[i] = x[i] + half_dt * k[i];
  weighted_sum += 2.0 * running(xs.data(), u, p);
  f(xs.data(), u, p, k.data());
  for (int i = 0; i < nx; ++i) xs[i] = x[i] + dt * k[i];
  weighted_sum += running(xs.data(), u, p);
  return (dt / 6.0) * weighted_sum;
}

}  // namespace ocp
