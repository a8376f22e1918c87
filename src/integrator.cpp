#include "ocp/integrator.h"

#include "ocp/types.h"

namespace ocp {

std::string IntegratorName(Integrator integrator) {
  switch (integrator) {
    case Integrator::kExplicitEuler: return "euler";
    case Integrator::kRK4: return "rk4";
  }
  return "unknown";
}

Integrator ParseIntegrator(const std::string& name) {
  if (name == "euler") return Integrator::kExplicitEuler;
  if (name == "rk4") return Integrator::kRK4;
  throw InvalidProblemError("integrator", "unknown integrator '" + name + "' (expected 'euler' or 'rk4')");
}

void ValidateIntegrator(Integrator integrator) {
  if (integrator != Integrator::kExplicitEuler && integrator != Integrator::kRK4) {
    throw InvalidProblemError("integrator", "unknown integrator value " +
                                                std::to_string(static_cast<int>(integrator)) +
                                                " (expected kExplicitEuler or kRK4)");
  }
}

void ValidateIntegratorSteps(int steps) {
  if (steps < 1) throw InvalidProblemError("integrator_steps", "must be >= 1, got " + std::to_string(steps));
}

}  // namespace ocp
