// Per-state bounds (ProblemDefinition::stage_state_bounds, one box per x_1..x_T): MISER3's
// time-varying path constraint x2(t) ≤ 8(t − 0.5)² − 0.5 written as bounds on each state instead
// of path inequalities gives the same optimum in every solver that takes bounds; the stored
// definition keeps what was given; sizes are checked by name.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ocp/shooting_form.h"
#include "problems/path_constrained_lq.h"
#include "solver_registry.h"

namespace ocp {
namespace {

// path_constrained_lq with its path rows g_k = x2_k − b(t_k) (k = 0..T−1) replaced by bounds
// x2_k ≤ b(t_k) on x_1..x_T: the two differ only at x_0 and x_T, where the boundary is 1.5 away.
Problem AsStateBounds(int T) {
  const Problem with_rows = tasks::MakePathConstrainedLq({T});
  ProblemDefinition def = with_rows.definition();
  const tasks::PathConstrainedLqConstants c;
  for (int k = 1; k <= T; ++k) {
    const double t = k * def.time_step, b = c.boundary_curvature * (t - 0.5) * (t - 0.5) - c.boundary_offset;
    def.stage_state_bounds.push_back(Bounds::Box(Vector::Constant(2, -INFINITY), (Vector(2) << INFINITY, b).finished()));
  }
  for (Stage& s : def.stages) s.path_constraint = nullptr;
  return Problem(std::move(def));
}

TEST(StageStateBounds, TheTimeVaryingBoundGivesThePathConstraintsOptimum) {
  const int T = 60;
  const Problem rows = tasks::MakePathConstrainedLq({T}), bounds = AsStateBounds(T);
  EXPECT_EQ(bounds.ConstraintsBeyondBoxes(), "state bounds");
  EXPECT_EQ(bounds.total_path_constraints(), 0);
  const SolveReport reference = RunSolver("ipopt", rows);
  ASSERT_EQ(reference.status, SolveStatus::kConverged) << reference.reason;
  for (const std::string solver : {"ipopt", "sqp", "pddp-al", "ilqr-al"}) {
    const SolveReport r = RunSolver(solver, bounds);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << solver << ": " << r.reason;
    EXPECT_NEAR(r.cost, reference.cost, 1e-7 * reference.cost) << solver;
    EXPECT_LT(r.max_bound_violation, 1e-7) << solver;
    // Active around t = 0.5 (x2 on the boundary), loose at the ends.
    const double b_middle = bounds.state_bounds(T / 2).upper[1];
    EXPECT_NEAR(r.states(1, T / 2), b_middle, 1e-5) << solver;
    EXPECT_LT(r.states(1, T), bounds.state_bounds(T).upper[1] - 1.0) << solver;
  }
}

TEST(StageStateBounds, TheStoredDefinitionKeepsWhatWasGiven) {
  const Problem p = tasks::MakePathConstrainedLq({10});
  EXPECT_TRUE(p.definition().stage_state_bounds.empty());
  EXPECT_TRUE(p.definition().stage_control_bounds.empty());
  EXPECT_FALSE(p.has_state_bounds());
  // A copy given one box means that box, on every state.
  ProblemDefinition def = p.definition();
  def.state_bounds = Bounds::Box(Vector::Constant(2, -5.0), Vector::Constant(2, 5.0));
  const Problem boxed(def);
  EXPECT_TRUE(boxed.has_state_bounds());
  for (int t = 1; t <= 10; ++t) EXPECT_EQ(boxed.state_bounds(t).upper[0], 5.0) << t;
}

TEST(StageStateBounds, SizesAreCheckedByName) {
  ProblemDefinition def = tasks::MakePathConstrainedLq({10}).definition();
  def.stage_state_bounds.assign(9, Bounds::Unbounded(2));
  try {
    Problem p(def);
    FAIL() << "9 boxes for 10 states accepted";
  } catch (const InvalidProblemError& e) {
    EXPECT_NE(std::string(e.what()).find("stage_state_bounds"), std::string::npos) << e.what();
  }
  def.stage_state_bounds.assign(10, Bounds::Unbounded(2));
  def.stage_state_bounds[3] = Bounds::Box(Vector::Constant(2, 1.0), Vector::Constant(2, 0.0));
  try {
    Problem p(def);
    FAIL() << "lower > upper accepted";
  } catch (const InvalidProblemError& e) {
    EXPECT_NE(std::string(e.what()).find("stage_state_bounds[3]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ocp
