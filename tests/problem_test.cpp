// Bad problem input raises InvalidProblemError naming the field; good input is kept as given.
#include "ocp/problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "ocp/autodiff.h"
#include "problems/cartpole.h"
#include "problems/pendulum.h"
#include "problems/quadratic_costs.h"
#include "problems/registry.h"

namespace ocp {
namespace {

using tasks::CartpoleDynamics;
using tasks::PendulumDynamics;

constexpr double kInf = std::numeric_limits<double>::infinity();

// u_0 + u_1 ≤ 1 (for a problem with two controls) and u ≤ 1 (one control).
struct TwoControlLimit {
  static constexpr int kNc = 1, kNx = 2, kNu = 2, kNp = 3;
  template <class T>
  void operator()(const T*, const T* u, const T*, T* g) const {
    g[0] = u[0] + u[1] - 1.0;
  }
};
struct OneControlLimit {
  static constexpr int kNc = 1, kNx = 2, kNu = 1, kNp = 3;
  template <class T>
  void operator()(const T*, const T* u, const T*, T* g) const {
    g[0] = u[0] - 1.0;
  }
};

ProblemDefinition ValidPendulum(int horizon = 10) {
  ProblemDefinition def;
  def.name = "test";
  def.stages.assign(horizon, Stage{MakeDiscretizedDynamics(PendulumDynamics{}, Integrator::kRK4, 0.05),
                                   MakeAutoDiffStageCost(tasks::DiagonalQuadraticStageCost<2, 1, 3>{})});
  def.terminal_cost = MakeAutoDiffTerminalCost(tasks::DiagonalQuadraticTerminalCost<2, 3>{});
  def.x0 = Vector::Zero(2);
  def.theta = Vector::Ones(3);
  return def;
}

// Expects that breaking the definition with `edit` throws naming `field`.
void ExpectRejected(const std::function<void(ProblemDefinition&)>& edit, const std::string& field) {
  ProblemDefinition def = ValidPendulum();
  edit(def);
  try {
    Problem problem(std::move(def));
    ADD_FAILURE() << "accepted a definition with a bad " << field;
  } catch (const InvalidProblemError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(Problem, ValidDefinitionFillsDefaults) {
  const Problem p(ValidPendulum(7));
  EXPECT_EQ(p.nx(), 2);
  EXPECT_EQ(p.nu(), 1);
  EXPECT_EQ(p.np(), 3);
  EXPECT_EQ(p.horizon(), 7);
  EXPECT_EQ(p.initial_controls().rows(), 1);
  EXPECT_EQ(p.initial_controls().cols(), 7);
  EXPECT_FALSE(p.control_bounds(3).IsBounded());
  EXPECT_EQ(p.theta_bounds().size(), 3);
  Vector x0(2);
  p.InitialState(p.nominal_theta(), x0);
  EXPECT_EQ(x0, Vector::Zero(2));
}

TEST(Problem, DefaultInitialControlsAreProjectedOnBounds) {
  ProblemDefinition def = ValidPendulum(4);
  def.control_bounds = Bounds::Box(Vector::Constant(1, 1.0), Vector::Constant(1, 2.0));
  const Problem p(def);
  EXPECT_EQ(p.initial_controls(), Matrix::Constant(1, 4, 1.0));
}

TEST(Problem, ZeroHorizonIsRejected) {
  ExpectRejected([](ProblemDefinition& d) { d.stages.clear(); }, "stages");
}

TEST(Problem, MissingModelsAreRejected) {
  ExpectRejected([](ProblemDefinition& d) { d.stages[3].dynamics = nullptr; }, "stages[3].dynamics");
  ExpectRejected([](ProblemDefinition& d) { d.stages[2].cost = nullptr; }, "stages[2].cost");
  ExpectRejected([](ProblemDefinition& d) { d.terminal_cost = nullptr; }, "terminal_cost");
}

TEST(Problem, DimensionMismatchesAreRejected) {
  ExpectRejected(
      [](ProblemDefinition& d) {
        d.stages[4].dynamics = MakeDiscretizedDynamics(CartpoleDynamics{}, Integrator::kRK4, 0.05);
      },
      "stages[4].dynamics.nx");
  ExpectRejected(
      [](ProblemDefinition& d) { d.stages[1].cost = MakeAutoDiffStageCost(tasks::DiagonalQuadraticStageCost<2, 2, 3>{}); },
      "stages[1].cost.nu");
  ExpectRejected(
      [](ProblemDefinition& d) { d.terminal_cost = MakeAutoDiffTerminalCost(tasks::DiagonalQuadraticTerminalCost<2, 1>{}); },
      "terminal_cost.np");
  ExpectRejected([](ProblemDefinition& d) { d.terminal_cost = d.stages[0].cost; }, "terminal_cost.nu");
  ExpectRejected([](ProblemDefinition& d) { d.x0 = Vector::Zero(3); }, "x0");
  ExpectRejected([](ProblemDefinition& d) { d.theta = Vector::Zero(2); }, "theta");
  ExpectRejected([](ProblemDefinition& d) { d.control_bounds = Bounds::Unbounded(2); }, "control_bounds.lower");
  ExpectRejected([](ProblemDefinition& d) { d.stage_control_bounds.assign(3, Bounds::Unbounded(1)); },
                 "stage_control_bounds");
  ExpectRejected([](ProblemDefinition& d) { d.initial_controls = Matrix::Zero(1, 9); }, "initial_controls");
  // A path constraint written for another control size, and a terminal constraint that takes u.
  ExpectRejected([](ProblemDefinition& d) { d.stages[3].path_constraint = MakeAutoDiffPathConstraint(TwoControlLimit{}); },
                 "stages[3].path_constraint.nu");
  ExpectRejected([](ProblemDefinition& d) { d.terminal_constraint = MakeAutoDiffPathConstraint(OneControlLimit{}); },
                 "terminal_constraint.nu");
}

TEST(Problem, NonFiniteValuesAreRejected) {
  ExpectRejected([](ProblemDefinition& d) { d.x0[1] = NAN; }, "x0[1]");
  ExpectRejected([](ProblemDefinition& d) { d.x0[0] = kInf; }, "x0[0]");
  ExpectRejected([](ProblemDefinition& d) { d.theta[2] = NAN; }, "theta[2]");
  ExpectRejected([](ProblemDefinition& d) { d.initial_controls = Matrix::Constant(1, 10, NAN); }, "initial_controls");
  ExpectRejected([](ProblemDefinition& d) { d.time_step = -1.0; }, "time_step");
}

TEST(Problem, InconsistentBoundsAreRejected) {
  ExpectRejected(
      [](ProblemDefinition& d) { d.control_bounds = Bounds::Box(Vector::Constant(1, 1.0), Vector::Constant(1, -1.0)); },
      "control_bounds[0]");
  ExpectRejected(
      [](ProblemDefinition& d) {
        d.theta_bounds = Bounds::Box(Vector::Zero(3), (Vector(3) << 2.0, NAN, 2.0).finished());
      },
      "theta_bounds.upper[1]");
  ExpectRejected(
      [](ProblemDefinition& d) {
        d.state_bounds = Bounds::Box((Vector(2) << 0.0, 5.0).finished(), (Vector(2) << 1.0, 4.0).finished());
      },
      "state_bounds[1]");
  ExpectRejected(
      [](ProblemDefinition& d) { d.theta_bounds = Bounds::Box(Vector::Constant(3, 2.0), Vector::Constant(3, 3.0)); },
      "theta[0]");  // nominal θ = 1 lies outside [2, 3]
  // Sides no value satisfies (Ipopt and the SQP "converged" with an infinite bound violation).
  ExpectRejected(
      [](ProblemDefinition& d) {
        d.state_bounds = Bounds::Box(Vector::Constant(2, INFINITY), Vector::Constant(2, INFINITY));
      },
      "state_bounds.lower[0]");
  ExpectRejected(
      [](ProblemDefinition& d) { d.control_bounds = Bounds::Box(Vector::Constant(1, -INFINITY), Vector::Constant(1, -INFINITY)); },
      "control_bounds.upper[0]");
}

TEST(Problem, BoundsReportViolation) {
  const Bounds b = Bounds::Box((Vector(2) << -1.0, -kInf).finished(), (Vector(2) << 1.0, 0.0).finished());
  EXPECT_TRUE(b.IsBounded());
  EXPECT_DOUBLE_EQ(b.Violation((Vector(2) << 0.0, -5.0).finished()), 0.0);
  EXPECT_DOUBLE_EQ(b.Violation((Vector(2) << -3.0, 0.5).finished()), 2.0);
  EXPECT_FALSE(Bounds::Unbounded(3).IsBounded());
}

// x_0(θ) = (θ_0, 0): the estimation-window case.
struct FirstStateFromTheta {
  static constexpr int kNx = 2, kNp = 3;
  template <class T>
  void operator()(const T* p, T* x0) const {
    x0[0] = p[0] * p[1];
    x0[1] = T(0.0);
  }
};

TEST(Problem, ParametricInitialStateAndItsDerivatives) {
  ProblemDefinition def = ValidPendulum();
  def.x0.resize(0);
  def.initial_state = MakeAutoDiffInitialState(FirstStateFromTheta{});
  def.theta = (Vector(3) << 2.0, 3.0, 1.0).finished();
  const Problem p(def);
  ASSERT_TRUE(p.has_parametric_initial_state());
  Vector x0(2);
  p.InitialState(p.nominal_theta(), x0);
  EXPECT_DOUBLE_EQ(x0[0], 6.0);
  Matrix J(2, 3), H(3, 3);
  p.initial_state_model().Jacobian(p.nominal_theta(), x0, J);
  EXPECT_DOUBLE_EQ(J(0, 0), 3.0);
  EXPECT_DOUBLE_EQ(J(0, 1), 2.0);
  EXPECT_DOUBLE_EQ(J(1, 2), 0.0);
  p.initial_state_model().WeightedHessian(p.nominal_theta(), (Vector(2) << 5.0, 7.0).finished(), H);
  EXPECT_DOUBLE_EQ(H(0, 1), 5.0);
  EXPECT_DOUBLE_EQ(H(1, 0), 5.0);
  EXPECT_DOUBLE_EQ(H(0, 0), 0.0);

  ProblemDefinition missing = ValidPendulum();
  missing.x0.resize(0);
  EXPECT_THROW(Problem{missing}, InvalidProblemError);
}

TEST(Problem, NamesAreOptionalCheckedAndDefaulted) {
  const Problem cartpole = tasks::MakeCartpole();
  EXPECT_EQ(cartpole.state_name(1), "pole angle [rad]");
  EXPECT_EQ(cartpole.control_name(0), "cart force [N]");
  EXPECT_EQ(cartpole.parameter_name(2), "pole half-length [m]");
  ProblemDefinition def = cartpole.definition();
  def.state_names.clear();
  def.parameter_names.clear();
  const Problem unnamed(def);
  EXPECT_EQ(unnamed.state_name(3), "x[3]");
  EXPECT_EQ(unnamed.parameter_name(0), "theta[0]");
  def.state_names = {"a", "b"};  // nx = 4
  try {
    Problem bad(def);
    FAIL() << "two names for four states accepted";
  } catch (const InvalidProblemError& e) {
    EXPECT_NE(std::string(e.what()).find("state_names"), std::string::npos) << e.what();
  }
  def.state_names = {"a", "b", "c", "speed, forward [m/s]"};  // would split a CSV row
  try {
    Problem bad(def);
    FAIL() << "a name with a comma accepted";
  } catch (const InvalidProblemError& e) {
    EXPECT_NE(std::string(e.what()).find("state_names[3]"), std::string::npos) << e.what();
  }
  // Switching-time problems name their durations after the modes.
  const Problem sto = tasks::FindTask("cartpole_sto").make({});
  EXPECT_NE(sto.parameter_name(0).find("duration of"), std::string::npos) << sto.parameter_name(0);
}

TEST(TaskRegistry, BuildsEveryTaskAndRejectsUnknownNames) {
  ASSERT_GE(tasks::AllTasks().size(), 5u);
  for (const auto& task : tasks::AllTasks()) {
    SCOPED_TRACE(task.name);
    const Problem p = task.make({});
    EXPECT_EQ(p.name(), task.name);
    EXPECT_GT(p.time_step(), 0.0);
    const Problem longer = task.make({2 * p.horizon(), Integrator::kExplicitEuler});
    EXPECT_EQ(longer.horizon(), 2 * p.horizon());
    // A longer horizon keeps the final time (finer steps; the COPS rate fits span their data), or,
    // on the tasks that say their step is fixed (cartpole_long, the estimation windows, whose
    // horizon is the window's length, the ant, whose stage is a fixed number of MuJoCo steps),
    // the step: continuation relies on which.
    if (task.fixed_time_step) {
      EXPECT_EQ(longer.time_step(), p.time_step());
    } else {
      EXPECT_NEAR(longer.time_step() * longer.horizon(), p.time_step() * p.horizon(), 1e-9 * p.time_step() * p.horizon());
    }
  }
  EXPECT_THROW(tasks::FindTask("segway"), std::invalid_argument);
  EXPECT_THROW(tasks::FindTask("cartpole").make({-3}), InvalidProblemError);
}

}  // namespace
}  // namespace ocp
