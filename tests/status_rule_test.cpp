// The status rule (ApplyStatusRule, solve_report.h): no solver reports a non-finite result as a
// solution. First the rule on hand-made reports, then every registered solver on a problem whose
// cost is NaN everywhere (NLopt's solvers called that "converged" with cost -nan before).
#include "ocp/solve_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "ocp/autodiff.h"
#include "problems/lqr.h"
#include "problems/registry.h"
#include "solver_registry.h"

namespace ocp {
namespace {

SolveReport Finite(SolveStatus status) {
  SolveReport r;
  r.status = status;
  r.reason = "the solver's test held";
  r.cost = 1.0;
  r.stationarity = 1e-9;
  r.states = Matrix::Zero(2, 3);
  r.controls = Matrix::Zero(1, 2);
  r.theta = Vector::Zero(1);
  return r;
}

TEST(StatusRule, FiniteReportsKeepTheirStatus) {
  for (SolveStatus s : {SolveStatus::kConverged, SolveStatus::kMaxIterations, SolveStatus::kNumericalFailure}) {
    SolveReport r = Finite(s);
    ApplyStatusRule(&r);
    EXPECT_EQ(r.status, s);
    EXPECT_EQ(r.reason, "the solver's test held");
  }
  SolveReport unstationary = Finite(SolveStatus::kMaxIterations);
  unstationary.stationarity = NAN;  // an iteration limit needs no stationarity measure
  ApplyStatusRule(&unstationary);
  EXPECT_EQ(unstationary.status, SolveStatus::kMaxIterations);
}

TEST(StatusRule, NonFiniteResultsAreNeverSolutions) {
  SolveReport r = Finite(SolveStatus::kConverged);
  r.cost = NAN;
  ApplyStatusRule(&r);
  EXPECT_EQ(r.status, SolveStatus::kDiverged);
  EXPECT_NE(r.reason.find("cost is not finite"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("the solver's test held"), std::string::npos) << r.reason;

  r = Finite(SolveStatus::kMaxIterations);
  r.controls(0, 1) = INFINITY;
  ApplyStatusRule(&r);
  EXPECT_EQ(r.status, SolveStatus::kDiverged);
  EXPECT_NE(r.reason.find("iterate"), std::string::npos) << r.reason;

  r = Finite(SolveStatus::kConverged);
  r.theta[0] = NAN;
  ApplyStatusRule(&r);
  EXPECT_EQ(r.status, SolveStatus::kDiverged);

  r = Finite(SolveStatus::kConverged);
  r.stationarity = INFINITY;
  ApplyStatusRule(&r);
  EXPECT_EQ(r.status, SolveStatus::kNumericalFailure);
  EXPECT_NE(r.reason.find("stationarity"), std::string::npos) << r.reason;

  r = Finite(SolveStatus::kConverged);
  r.max_bound_violation = INFINITY;
  ApplyStatusRule(&r);
  EXPECT_EQ(r.status, SolveStatus::kNumericalFailure);
}

TEST(StatusRule, AnIterationLimitSaysHowTheCostWasMoving) {
  SolveReport r = Finite(SolveStatus::kMaxIterations);
  for (int k = 0; k <= 100; ++k) r.history.push_back({k, 0.0, 100.0 - 0.5 * k, 0.0, 0.0, 1.0, 0.0});
  ApplyStatusRule(&r);
  EXPECT_EQ(r.status, SolveStatus::kMaxIterations);
  // The last tenth: iterations 90 → 100, J 55 → 50, a 9 % fall.
  EXPECT_EQ(r.reason, "the solver's test held; over its last 10 iterations the cost went 55 -> 50 (-0.091 relative)");
  ApplyStatusRule(&r);  // a nested solver's report is annotated once
  EXPECT_EQ(r.reason.find(kIterationLimitProgressMark), r.reason.rfind(kIterationLimitProgressMark));
  SolveReport converged = Finite(SolveStatus::kConverged);
  converged.history = r.history;
  ApplyStatusRule(&converged);
  EXPECT_EQ(converged.reason, "the solver's test held");

  // Every registered solver that stops at its limit says so with the note (the cart-pole from
  // u = 0 in 3 iterations: no solver converges that fast).
  const Problem cartpole = tasks::FindTask("cartpole").make({});
  const SolverSettings three{{"max_iterations", "3"}};
  int limited_runs = 0;
  for (const SolverInfo& info : AllSolvers()) {
    try {
      ValidateSolverSettings(info.name, three);
    } catch (const std::invalid_argument&) {
      continue;  // a solver without that option
    }
    const SolveReport limited = RunSolver(info.name, cartpole, three);
    if (limited.status != SolveStatus::kMaxIterations) continue;
    ++limited_runs;
    EXPECT_NE(limited.reason.find(kIterationLimitProgressMark), std::string::npos) << info.name << ": " << limited.reason;
  }
  EXPECT_GE(limited_runs, 8);  // ddp, ilqr, pddp, pddp-gn, their -ms forms, ipopt, sqp at least
}

// ℓ = √(-1 - x₀²): NaN at every point, with NaN derivatives.
struct NanStageCost {
  static constexpr int kNx = 4, kNu = 2, kNp = 1;
  template <class T>
  T operator()(const T* x, const T* u, const T* /*p*/) const {
    using std::sqrt;
    return sqrt(-1.0 - x[0] * x[0]) + 0.0 * u[0];
  }
};

TEST(StatusRule, NoSolverConvergesOnACostThatIsNaNEverywhere) {
  ProblemDefinition def = tasks::MakeLqr().definition();
  for (Stage& stage : def.stages) stage.cost = MakeAutoDiffStageCost(NanStageCost{});
  const Problem p(def);
  for (const SolverInfo& info : AllSolvers()) {
    const SolveReport r = RunSolver(info.name, p, {});
    EXPECT_FALSE(r.usable()) << info.name << ": " << SolveStatusName(r.status) << ", " << r.reason;
    EXPECT_FALSE(r.reason.empty()) << info.name;
  }
}

// From U = 1e150 on the LQR (J ≈ 1e301): a relative test must not call the start a solution.
// Every solver either reaches the optimum (what DDP finds from the task's guess with θ fixed,
// PDDP with θ free) or does not say converged.
TEST(StatusRule, AnAbsurdGuessIsNotASolution) {
  const Problem reference = tasks::MakeLqr();
  const double fixed_theta = RunSolver("ddp", reference, {}).cost;
  const double free_theta = RunSolver("pddp", reference, {}).cost;
  ProblemDefinition def = reference.definition();
  def.initial_controls = Matrix::Constant(reference.nu(), reference.horizon(), 1e150);
  const Problem p(def);
  for (const SolverInfo& info : AllSolvers()) {
    const SolveReport r = RunSolver(info.name, p, {});
    std::printf("%-22s %-18s %3d it  cost %.6g  %s\n", info.name.c_str(), SolveStatusName(r.status).c_str(),
                r.iterations, r.cost, r.reason.c_str());
    if (r.status == SolveStatus::kConverged) {
      const bool at_an_optimum = std::abs(r.cost - fixed_theta) <= 1e-4 * fixed_theta ||
                                 std::abs(r.cost - free_theta) <= 1e-4 * free_theta;
      EXPECT_TRUE(at_an_optimum) << info.name << ": cost " << r.cost << ", " << r.reason;
    }
  }
}

// x⁺ = 1e7·x whatever u does: every rollout overflows. No solver may call that a solution.
struct ExplodingDynamics {
  static constexpr int kNx = 4, kNu = 2, kNp = 1;
  template <class T>
  void operator()(const T* x, const T* u, const T* /*p*/, T* x_next) const {
    for (int i = 0; i < 4; ++i) x_next[i] = 1e7 * x[i] + 0.0 * u[i % 2];
  }
};

TEST(StatusRule, DivergingDynamicsAreNeverSolutions) {
  ProblemDefinition def = tasks::MakeLqr().definition();
  for (Stage& stage : def.stages) stage.dynamics = MakeAutoDiffDynamics(ExplodingDynamics{});
  const Problem p(def);
  for (const SolverInfo& info : AllSolvers()) {
    const SolveReport r = RunSolver(info.name, p, {});
    EXPECT_FALSE(r.usable()) << info.name << ": " << SolveStatusName(r.status) << ", cost " << r.cost << ", "
                             << r.reason;
  }
}

// The pendulum with φ ≥ 3 from the first step on (the torque limit cannot get there): no solver
// that takes state bounds may say converged; the others refuse the problem by name.
TEST(StatusRule, UnreachableStateBoundsAreNeverConverged) {
  ProblemDefinition def = tasks::FindTask("pendulum").make({}).definition();
  def.state_bounds = Bounds::Box((Vector(2) << 3.0, -INFINITY).finished(), (Vector(2) << INFINITY, INFINITY).finished());
  const Problem p(def);
  for (const SolverInfo& info : AllSolvers()) {
    const SolveReport r = RunSolver(info.name, p, {});
    EXPECT_NE(r.status, SolveStatus::kConverged) << info.name << ": " << r.reason;
    EXPECT_FALSE(r.reason.empty()) << info.name;
  }
}

}  // namespace
}  // namespace ocp
