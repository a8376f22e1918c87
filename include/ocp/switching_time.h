// Multi-mode problems and switching-time optimisation (DESIGN.md §2; the PDDP talk's hybrid
// systems): an ordered list of modes, mode i with continuous dynamics f^(i)(x, u; φ), running
// cost L^(i)(x, u; φ), end-of-mode cost e^(i)(x; φ) and N_i stages, becomes one parameterized
// Problem whose θ = (d_1, ..., d_M, φ) holds the mode durations d_i (and physical parameters φ):
//   mode i runs in normalised time τ ∈ [0, 1] with Δτ = 1/N_i and dx/dτ = d_i f^(i)(x, u; φ),
//   integrated by the task's integrator (x⁺ = x + d_i f^(i) Δτ for Euler, as on the slides);
//   stage cost = ∫ d_i L^(i) dτ over the stage by the same integrator's quadrature (Euler:
//   d_i L Δτ; RK4: d_i Δτ/6 (L1 + 2 L2 + 2 L3 + L4) at the RK4 nodes, exactly what integrating the
//   cost as an extra state would give);
//   e^(i)(x) is charged at the first state of mode i + 1 (its stage cost) and, for the last mode,
//   in the terminal cost, plus the problem's final cost Φ(x; φ).
// The total time Σ d_i is free, fixed by a terminal equality constraint Σ d_i − T_total = 0 (for
// the augmented-Lagrangian shooting solvers, Ipopt and the SQP), or fixed softly by a penalty
// ½ w (Σ d_i − T_total)² in the terminal cost (for plain PDDP; it moves the optimum by O(1/w)).
// Durations are bounded below by min_duration > 0. Every form (shooting, transcription) takes
// the result unchanged.
//
// Mode models are written like any model (autodiff.h), with kNp = P physical parameters
// (0 if none): dynamics f(x, u, φ, xdot), running cost L(x, u, φ), end cost e(x, φ), and an
// optional path inequality g(x, u, φ) ≤ 0 imposed at every stage of the mode (WithPathConstraint).
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ocp/autodiff.h"
#include "ocp/integrator.h"
#include "ocp/problem.h"
#include "ocp/running_cost.h"

namespace ocp {

// One mode, compiled against θ = (d_1..d_M, φ); made by MakeMode.
struct Mode {
  std::string name;
  int stages = 0;                                           // N_i
  std::shared_ptr<const DynamicsModel> dynamics;            // one stage of mode i
  std::shared_ptr<const CostModel> running_cost;            // ∫ d_i L^(i) over one stage
  std::shared_ptr<const CostModel> end_cost_as_stage;       // e^(i)(x) as a stage cost (nu inputs ignored)
  std::shared_ptr<const CostModel> end_cost_as_terminal;    // e^(i)(x) as a terminal cost
  Bounds control_bounds;                                    // this mode's u bounds (empty: the problem's)
  std::shared_ptr<const ConstraintModel> path_constraint;   // optional g^(i)(x, u; φ) ≤ 0 at every stage
};

namespace switching_time_internal {

// dx/dτ = d_i f(x, u; φ).
template <class F, int M>
struct DurationScaled {
  static constexpr int kNx = F::kNx, kNu = F::kNu, kNp = M + F::kNp;
  F f;
  int mode;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    f(x, u, p + M, xdot);
    for (int i = 0; i < kNx; ++i) xdot[i] *= p[mode];
  }
};

// d_i L(x, u; φ): the running cost per unit of normalised time τ, integrated along DurationScaled
// by running_cost.h's quadrature (the file comment's ∫ d_i L dτ).
template <class L, int M>
struct DurationScaledCost {
  static constexpr int kNx = L::kNx, kNu = L::kNu, kNp = M + L::kNp;
  L l;
  int mode;
  template <class T>
  T operator()(const T* x, const T* u, const T* p) const {
    return p[mode] * l(x, u, p + M);
  }
};

// e(x; φ) seen as a stage cost (x, u, θ) and as a terminal cost (x, θ).
template <class E, int M, int NU>
struct EndAsStage {
  static constexpr int kNx = E::kNx, kNu = NU, kNp = M + E::kNp;
  E e;
  template <class T>
  T operator()(const T* x, const T*, const T* p) const {
    return e(x, p + M);
  }
};
// g(x, u; φ) seen as a path constraint of (x, u, θ).
template <class G, int M>
struct PathOfMode {
  static constexpr int kNc = G::kNc, kNx = G::kNx, kNu = G::kNu, kNp = M + G::kNp;
  G g;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* out) const {
    g(x, u, p + M, out);
  }
};
template <class E, int M>
struct EndAsTerminal {
  static constexpr int kNx = E::kNx, kNp = M + E::kNp;
  E e;
  template <class T>
  T operator()(const T* x, const T* p) const {
    return e(x, p + M);
  }
};

}  // namespace switching_time_internal

// Mode `index` (0-based) of M, with N = `stages` stages.
template <int M, class Dynamics, class RunningCost, class EndCost>
Mode MakeMode(std::string name, int index, int stages, Dynamics f, RunningCost running, EndCost end,
              Integrator integrator, Bounds control_bounds = {}) {
  static_assert(Dynamics::kNp == RunningCost::kNp && Dynamics::kNp == EndCost::kNp,
                "a mode's dynamics, running cost and end cost take the same physical parameters");
  static_assert(RunningCost::kNx == Dynamics::kNx && EndCost::kNx == Dynamics::kNx, "state sizes differ");
  static_assert(RunningCost::kNu == Dynamics::kNu, "control sizes differ");
  if (index < 0 || index >= M) throw InvalidProblemError("modes[" + std::to_string(index) + "]", "index out of range");
  if (stages < 1) throw InvalidProblemError("modes[" + std::to_string(index) + "].stages", "must be >= 1");
  namespace in = switching_time_internal;
  const double dtau = 1.0 / stages;
  Mode mode;
  mode.name = std::move(name);
  mode.stages = stages;
  mode.dynamics = MakeDiscretizedDynamics(in::DurationScaled<Dynamics, M>{f, index}, integrator, dtau);
  mode.running_cost = MakeIntegratedRunningCost(in::DurationScaled<Dynamics, M>{f, index},
                                                in::DurationScaledCost<RunningCost, M>{running, index},
                                                integrator, dtau);
  mode.end_cost_as_stage = MakeAutoDiffStageCost(in::EndAsStage<EndCost, M, Dynamics::kNu>{end});
  mode.end_cost_as_terminal = MakeAutoDiffTerminalCost(in::EndAsTerminal<EndCost, M>{end});
  mode.control_bounds = std::move(control_bounds);
  return mode;
}

// Adds the path inequality g(x, u; φ) ≤ 0 (a path-constraint model, autodiff.h, with kNp = P) to
// every stage of a mode of M (a minimum altitude, an envelope limit).
template <int M, class PathConstraint>
Mode WithPathConstraint(Mode mode, PathConstraint g) {
  mode.path_constraint = MakeAutoDiffPathConstraint(switching_time_internal::PathOfMode<PathConstraint, M>{g});
  return mode;
}

// How Σ d_i is treated.
enum class TotalTimeRule { kFree, kConstraint, kPenalty };

struct SwitchingTimeDefinition {
  std::string name;
  std::vector<Mode> modes;
  Vector x0;
  Vector durations;                   // initial d_i, size M (> 0)
  Vector physical_parameters;         // φ, size P (empty if none)
  Bounds physical_bounds;             // bounds on φ (empty: unbounded)
  double min_duration = 1e-3;         // lower bound of every d_i
  double max_duration = std::numeric_limits<double>::infinity();
  TotalTimeRule total_time_rule = TotalTimeRule::kFree;
  double total_time = 0.0;            // T_total for kConstraint / kPenalty
  double total_time_penalty = 1e6;    // w for kPenalty
  std::shared_ptr<const CostModel> final_cost;  // Φ(x; θ) (terminal, np = M + P); null: none
  Bounds control_bounds;              // for modes without their own (empty: unbounded)
  Bounds state_bounds;                // on x_1..x_T, all modes (empty: unbounded)
  Matrix initial_controls;            // nu × Σ N_i; empty: zeros projected on the bounds
  // nx × (Σ N_i + 1) state guess for the solvers whose states are variables (transcription,
  // multiple shooting; ProblemDefinition::initial_states); empty: the rollout of the controls.
  Matrix initial_states;
  // Optional "name [unit]" lists (ProblemDefinition's); θ's names are "duration of <mode> [s]"
  // followed by physical_parameter_names (give one per φ, or none when P = 0).
  std::vector<std::string> state_names, control_names, physical_parameter_names;
};

// The parameterized problem (see the file comment). Throws InvalidProblemError naming the field.
Problem MakeSwitchingTimeProblem(const SwitchingTimeDefinition& definition);

// First stage of each mode (size M + 1, the last entry = T).
std::vector<int> ModeStartStages(const SwitchingTimeDefinition& definition);
// Physical time of every state x_0..x_T for durations d (size T + 1), mode boundaries included.
Vector StageTimes(const SwitchingTimeDefinition& definition, const ConstVectorRef& durations);

}  // namespace ocp
