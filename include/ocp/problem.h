// The optimal-control problem, stated once for every form (DESIGN.md §2):
//
//   min_{U, θ}  Σ_{t=0}^{T-1} ℓ_t(x_t, u_t; θ) + Φ(x_T; θ)
//   s.t.        x_{t+1} = F_t(x_t, u_t; θ),   x_0 = x̂_0 or x_0(θ),
//               u_lo ≤ u_t ≤ u_hi,  θ_lo ≤ θ ≤ θ_hi,  x_lo ≤ x_t ≤ x_hi (t ≥ 1),
//               c_T(x_T; θ) = 0 (optional terminal equality constraint),
//               g_t(x_t, u_t; θ) ≤ 0, t = 0..T-1 (optional path inequalities, per stage).
//
// Fill a ProblemDefinition (plain data, mutable), then construct a Problem from it: the
// constructor checks every rule and throws InvalidProblemError naming the field. A Problem is
// immutable and cheap to copy (models are shared), so it can be handed to several solvers and
// threads; solvers keep their own workspaces.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ocp/constraint_model.h"
#include "ocp/cost_model.h"
#include "ocp/dynamics_model.h"
#include "ocp/initial_state_model.h"
#include "ocp/types.h"

namespace ocp {

// Elementwise box lower ≤ v ≤ upper; ±infinity for an unbounded side.
struct Bounds {
  Vector lower;  // size n (or empty in a definition: unbounded)
  Vector upper;  // size n (or empty in a definition: unbounded)

  static Bounds Unbounded(int n);
  static Bounds Box(const Vector& lower, const Vector& upper) { return Bounds{lower, upper}; }
  // True if any side of any component is finite.
  bool IsBounded() const;
  // Largest amount by which v leaves the box (0 inside).
  double Violation(const ConstVectorRef& v) const;
  int size() const { return static_cast<int>(lower.size()); }
};

// Throws InvalidProblemError naming `field` unless b is a box some value satisfies: lower and
// upper both of size n, no NaN, lower ≤ upper, lower < +∞ and upper > -∞. (Problem and the
// estimation window check their bounds with it; an empty pair is for the caller to allow.)
void ValidateBounds(const std::string& field, int n, const Bounds& b);

// One stage t: its dynamics F_t, stage cost ℓ_t and optional path inequalities g_t (a mode per
// stage, so multi-mode tasks fit; a time-varying constraint is one model per stage).
struct Stage {
  std::shared_ptr<const DynamicsModel> dynamics;           // x_{t+1} = F_t(x_t, u_t; θ)
  std::shared_ptr<const CostModel> cost;                   // ℓ_t(x_t, u_t; θ)
  std::shared_ptr<const ConstraintModel> path_constraint = nullptr;  // optional g_t(x_t, u_t; θ) ≤ 0
};

// Everything a problem consists of, as plain fields (see Problem for the rules).
struct EstimationWindow;  // least_squares_form.h

struct ProblemDefinition {
  std::string name;                                   // task name, for reports
  std::vector<Stage> stages;                          // the T stages; T ≥ 1
  std::shared_ptr<const CostModel> terminal_cost;     // Φ(x_T; θ), a CostModel with nu = 0
  std::shared_ptr<const ConstraintModel> terminal_constraint;  // optional c_T(x_T; θ) = 0, a model with nu = 0
  std::shared_ptr<const ConstraintModel> terminal_inequality;  // optional h(x_T; θ) ≤ 0, a model with nu = 0
  Vector x0;                                          // fixed initial state (size nx) ...
  std::shared_ptr<const InitialStateModel> initial_state;  // ... or x_0(θ); then x0 may be empty
  Vector theta;                                       // nominal θ (size np): the guess when θ is optimised
  Bounds theta_bounds;                                // θ_lo ≤ θ ≤ θ_hi; empty = unbounded
  Bounds control_bounds;                              // u bounds for every stage; empty = unbounded
  std::vector<Bounds> stage_control_bounds;           // optional per-stage override; empty or size T
  Bounds state_bounds;                                // bounds on x_1..x_T; empty = unbounded
  std::vector<Bounds> stage_state_bounds;             // optional per-state override: empty or size T, entry t for x_{t+1}
  Matrix initial_controls;                            // nu × T initial guess; empty = zeros projected on the bounds
  // Optional nx × (T+1) state guess for the solvers whose states are variables (multiple
  // shooting, transcription); x_0 is replaced by the initial state. Empty = the rollout of
  // initial_controls (what single shooting always uses).
  Matrix initial_states;
  double time_step = 0.0;                             // seconds per stage, for plots and reports (0: not a timed task)
  Vector times;                                       // optional t_0..t_T [s] of a non-uniform grid (time_grid.h), for plots and tables
  // Optional names with units, "name [unit]" (e.g. "pole angle [rad]"), for tables and plots:
  // empty, or one per state / control / parameter.
  std::vector<std::string> state_names, control_names, parameter_names;
  // Set by LeastSquaresForm::ShootingProblem: the estimation window this problem is the
  // shooting form of, so that least-squares solvers (Ceres) take the same task as the others.
  // Empty for every other problem.
  std::shared_ptr<const EstimationWindow> least_squares_window;
};

class Problem {
 public:
  // Checks the definition and throws InvalidProblemError naming the first field that breaks a
  // rule: T = 0, missing models, dimensions that disagree between models and vectors,
  // non-finite x0 / θ / initial controls, NaN bounds or lower > upper, θ outside its bounds.
  explicit Problem(ProblemDefinition definition);

  const std::string& name() const { return def_.name; }
  int nx() const { return nx_; }
  int nu() const { return nu_; }
  int np() const { return np_; }
  // Number of stages T (controls u_0..u_{T-1}, states x_0..x_T).
  int horizon() const { return static_cast<int>(def_.stages.size()); }
  double time_step() const { return def_.time_step; }
  // "name [unit]" of state i, control i, parameter i, or "x[i]", "u[i]", "theta[i]" if unnamed.
  std::string state_name(int i) const;
  std::string control_name(int i) const;
  std::string parameter_name(int i) const;
  // The time of x_k (k = 0..T): `times` if given, else k · time_step.
  double time(int k) const { return def_.times.size() > 0 ? def_.times[k] : k * def_.time_step; }

  const DynamicsModel& dynamics(int t) const { return *def_.stages[t].dynamics; }
  const CostModel& stage_cost(int t) const { return *def_.stages[t].cost; }
  const CostModel& terminal_cost() const { return *def_.terminal_cost; }
  // True if a terminal equality constraint c_T(x_T; θ) = 0 is part of the problem.
  bool has_terminal_constraint() const { return def_.terminal_constraint != nullptr; }
  // Number of terminal constraints (0 if none).
  int num_terminal_constraints() const { return def_.terminal_constraint ? def_.terminal_constraint->nc() : 0; }
  const ConstraintModel& terminal_constraint() const { return *def_.terminal_constraint; }
  // The terminal inequality h(x_T; θ) ≤ 0 (from MakeAutoDiffTerminalConstraint, like c_T), or
  // nullptr; the transcription slacks it like a path inequality, the -al loop adds its PHR terms.
  const ConstraintModel* terminal_inequality() const { return def_.terminal_inequality.get(); }
  int num_terminal_inequalities() const { return def_.terminal_inequality ? def_.terminal_inequality->nc() : 0; }
  // The path inequality g_t ≤ 0 of stage t, or nullptr if the stage has none.
  const ConstraintModel* path_constraint(int t) const { return def_.stages[t].path_constraint.get(); }
  // Number of path inequalities of stage t (0 if none), and over all stages.
  int num_path_constraints(int t) const { return path_constraint(t) ? path_constraint(t)->nc() : 0; }
  int total_path_constraints() const { return total_path_constraints_; }
  // What the problem has beyond control and parameter bounds, in words ("terminal equality
  // constraints", "terminal inequalities", "state bounds", "path inequalities"; empty if
  // nothing): the constraints that
  // plain shooting solvers cannot take.
  std::string ConstraintsBeyondBoxes() const;

  // True if x_0 depends on θ.
  bool has_parametric_initial_state() const { return def_.initial_state != nullptr; }
  // The model x_0(θ); only if has_parametric_initial_state().
  const InitialStateModel& initial_state_model() const { return *def_.initial_state; }
  // x0 = x̂_0 or x_0(θ).
  void InitialState(const ConstVectorRef& theta, VectorRef x0) const;

  const Vector& nominal_theta() const { return def_.theta; }
  const Bounds& theta_bounds() const { return def_.theta_bounds; }
  const Bounds& control_bounds(int t) const { return control_bounds_[t]; }
  // Bounds on x_t, t = 1..T (x_0 is given: unbounded); stage_state_bounds or the one box.
  const Bounds& state_bounds(int t) const { return state_bounds_[t - 1]; }
  // True if some x_t (t = 1..T) has a finite bound.
  bool has_state_bounds() const { return has_state_bounds_; }
  // The nu × T initial control guess.
  const Matrix& initial_controls() const { return def_.initial_controls; }
  // The nx × (T+1) state guess, or empty (see ProblemDefinition::initial_states).
  const Matrix& initial_states() const { return def_.initial_states; }

  // The window this problem is the shooting form of (LeastSquaresForm), or nullptr.
  const EstimationWindow* least_squares_window() const { return def_.least_squares_window.get(); }

  // The stored definition (after defaults were filled in).
  const ProblemDefinition& definition() const { return def_; }

 private:
  ProblemDefinition def_;
  int nx_ = 0, nu_ = 0, np_ = 0, total_path_constraints_ = 0;
  bool has_state_bounds_ = false;
  std::vector<Bounds> control_bounds_, state_bounds_;  // per stage (u_t) and per state (x_1..x_T)
};

}  // namespace ocp
