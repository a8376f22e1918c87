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

}  // namespace ocp
