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
// Throws InvalidProblemError("integrator_steps", ...) unless steps >= 1.
void ValidateIntegratorSteps(int steps);

// One step of `integrator` from time t0 with step dt on a continuous model that takes the time,
// rhs(t, x, u, p, xdot) (t a double: times are known per stage), templated on the scalar. The RK4
// nodes are at t0, t0 + dt/2 (twice) and t0 + dt. NX is the state size.
template <int NX, class Rhs, class T>
void IntegrateStepInTime(const Rhs& rhs, Integrator integrator, double t0, double dt, const T* x, const T* u,
                         const T* p, T* x_next) {
  std::array<T, NX> k1;
  rhs(t0, x, u, p, k1.data());
  if (integrator == Integrator::kExplicitEuler) {
    for (int i = 0; i < NX; ++i) x_next[i] = x[i] + dt * k1[i];
    return;
  }
  // RK4: k2 = f(x + dt/2 k1), k3 = f(x + dt/2 k2), k4 = f(x + dt k3),
  //      x⁺ = x + dt/6 (k1 + 2 k2 + 2 k3 + k4).
  const double half_dt = 0.5 * dt;
  std::array<T, NX> k2, k3, k4, xs;
  for (int i = 0; i < NX; ++i) xs[i] = x[i] + half_dt * k1[i];
  rhs(t0 + half_dt, xs.data(), u, p, k2.data());
  for (int i = 0; i < NX; ++i) xs[i] = x[i] + half_dt * k2[i];
  rhs(t0 + half_dt, xs.data(), u, p, k3.data());
  for (int i = 0; i < NX; ++i) xs[i] = x[i] + dt * k3[i];
  rhs(t0 + dt, xs.data(), u, p, k4.data());
  const double sixth_dt = dt / 6.0;
  for (int i = 0; i < NX; ++i) x_next[i] = x[i] + sixth_dt * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

// ∫_{t0}^{t0+dt} ℓ(s, x(s), u; θ) ds over one step of `integrator` from x, u held: exactly the
// value the integrator would give a cost carried as an extra state q̇ = ℓ (Euler: dt ℓ(t0, x);
// RK4: dt/6 (ℓ1 + 2 ℓ2 + 2 ℓ3 + ℓ4) at the RK4 nodes of IntegrateStepInTime), so the cost is as
// accurate as the state (RK4: O(dt⁴) over a horizon) without the extra state. The fourth node
// needs only k3: three model calls, not four. rhs(t, x, u, p, xdot); running(t, x, u, p) = ℓ
// per unit time.
template <int NX, class Rhs, class Running, class T>
T IntegrateRunningCostInTime(const Rhs& rhs, const Running& running, Integrator integrator, double t0, double dt,
                             const T* x, const T* u, const T* p) {
  if (integrator == Integrator::kExplicitEuler) return dt * running(t0, x, u, p);
  const double half_dt = 0.5 * dt;
  std::array<T, NX> k, xs;
  T weighted_sum = running(t0, x, u, p);
  rhs(t0, x, u, p, k.data());
  for (int i = 0; i < NX; ++i) xs[i] = x[i] + half_dt * k[i];
  weighted_sum += 2.0 * running(t0 + half_dt, xs.data(), u, p);
  rhs(t0 + half_dt, xs.data(), u, p, k.data());
  for (int i = 0; i < NX; ++i) xs[i] = x[i] + half_dt * k[i];
  weighted_sum += 2.0 * running(t0 + half_dt, xs.data(), u, p);
  rhs(t0 + half_dt, xs.data(), u, p, k.data());
  for (int i = 0; i < NX; ++i) xs[i] = x[i] + dt * k[i];
  weighted_sum += running(t0 + dt, xs.data(), u, p);
  return (dt / 6.0) * weighted_sum;
}

namespace integrator_internal {
// A time-invariant model or cost seen as one that takes (and ignores) the time.
template <class F>
struct IgnoringTime {
  const F& f;
  template <class T>
  void operator()(double, const T* x, const T* u, const T* p, T* out) const {
    f(x, u, p, out);
  }
  template <class T>
  T operator()(double, const T* x, const T* u, const T* p) const {
    return f(x, u, p);
  }
};
}  // namespace integrator_internal

// One step of `integrator` with step dt on the time-invariant continuous model `f`.
// Model is a continuous model: kNx, kNu, kNp and operator()(x, u, p, xdot).
template <class Model, class T>
void IntegrateStep(const Model& f, Integrator integrator, double dt, const T* x, const T* u,
                   const T* p, T* x_next) {
  IntegrateStepInTime<Model::kNx>(integrator_internal::IgnoringTime<Model>{f}, integrator, 0.0, dt, x, u, p, x_next);
}

// ∫ ℓ over one step of a time-invariant model and running cost (IntegrateRunningCostInTime).
// Running is a stage cost: kNx, kNu, kNp and operator()(x, u, p) returning ℓ per unit time.
template <class Model, class Running, class T>
T IntegrateRunningCost(const Model& f, const Running& running, Integrator integrator, double dt, const T* x,
                       const T* u, const T* p) {
  return IntegrateRunningCostInTime<Model::kNx>(integrator_internal::IgnoringTime<Model>{f},
                                                integrator_internal::IgnoringTime<Running>{running}, integrator, 0.0,
                                                dt, x, u, p);
}

// `steps` steps of `integrator`, each of dt / steps, with u held over all of them: one stage of a
// shooting grid integrated more finely than its control grid (acados' num_steps per shooting
// interval). Where the optimiser moves the step itself (t_f as a parameter), a single coarse step
// can be exploited: it gains "range" from the integration error rather than the physics.
template <class Model, class T>
void IntegrateSteps(const Model& f, Integrator integrator, double dt, int steps, const T* x, const T* u,
                    const T* p, T* x_next) {
  if (steps == 1) return IntegrateStep(f, integrator, dt, x, u, p, x_next);
  std::array<T, Model::kNx> current, next;
  for (int i = 0; i < Model::kNx; ++i) current[i] = x[i];
  const double h = dt / steps;
  for (int k = 0; k < steps; ++k) {
    IntegrateStep(f, integrator, h, current.data(), u, p, next.data());
    current = next;
  }
  for (int i = 0; i < Model::kNx; ++i) x_next[i] = current[i];
}

// ∫ ℓ over the same `steps` steps as IntegrateSteps: the sum of each step's IntegrateRunningCost,
// the state advanced between them.
template <class Model, class Running, class T>
T IntegrateRunningCostSteps(const Model& f, const Running& running, Integrator integrator, double dt, int steps,
                            const T* x, const T* u, const T* p) {
  if (steps == 1) return IntegrateRunningCost(f, running, integrator, dt, x, u, p);
  std::array<T, Model::kNx> current, next;
  for (int i = 0; i < Model::kNx; ++i) current[i] = x[i];
  const double h = dt / steps;
  T sum = IntegrateRunningCost(f, running, integrator, h, current.data(), u, p);
  for (int k = 1; k < steps; ++k) {
    IntegrateStep(f, integrator, h, current.data(), u, p, next.data());
    current = next;
    sum += IntegrateRunningCost(f, running, integrator, h, current.data(), u, p);
  }
  return sum;
}

}  // namespace ocp
