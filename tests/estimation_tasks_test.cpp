// The estimation tasks of the CLI and the least-squares solvers in the registry: on exact data
// every solver of the window's full-state problem (PDDP, PDDP-GN, Ipopt, the SQP, Ceres) returns
// the data's θ and the same cost, and Ceres' single shooting (no process noise: exact data fit
// it too) returns θ as well; on noisy data they agree with each other. Ceres on a task that is
// not a window is invalid_problem, by name; its settings are checked like every solver's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ceres/ceres_estimator.h"
#include "problems/estimation_windows.h"
#include "problems/gas_oil.h"
#include "problems/marine.h"
#include "problems/methanol.h"
#include "problems/registry.h"
#include "solver_registry.h"

namespace ocp {
namespace {

struct Case {
  const char* name;
  EstimationWindow (*make)(const tasks::EstimationWindowOptions&);
  Vector theta_true;
  double theta_scale;  // θ's smallest scale: tolerances are relative to max(scale, |θ_i|)
};

std::vector<Case> Windows() {
  return {{"pendulum_window", tasks::MakePendulumWindow, (Vector(3) << 1.0, 1.0, 0.1).finished(), 1.0},
          {"cartpole_window", tasks::MakeCartpoleWindow, (Vector(3) << 1.0, 0.1, 0.5).finished(), 1.0},
          {"quadrotor_window", tasks::MakeQuadrotorWindow,
           (Vector(5) << 0.6, 0.225, 5.5e-3, 5.2e-3, 9.5e-3).finished(), 5e-3}};
}

const char* kFullStateSolvers[] = {"pddp", "pddp-gn", "ipopt", "sqp", "ceres"};

TEST(EstimationTasks, ExactDataGiveTheDatasThetaInEverySolver) {
  for (const Case& c : Windows()) {
    tasks::EstimationWindowOptions o;
    o.noise = 0.0;
    o.horizon = 40;
    const Problem problem = LeastSquaresForm(c.make(o)).ShootingProblem();
    ASSERT_NE(problem.least_squares_window(), nullptr);
    for (const char* solver : kFullStateSolvers) {
      const SolveReport r = RunSolver(solver, problem, {});
      ASSERT_EQ(r.status, SolveStatus::kConverged) << c.name << " " << solver << ": " << r.reason;
      EXPECT_LT(r.cost, 1e-12) << c.name << " " << solver;
      for (int i = 0; i < c.theta_true.size(); ++i)
        EXPECT_NEAR(r.theta(i), c.theta_true(i), 1e-6 * std::max(c.theta_scale, c.theta_true(i))) << c.name << " " << solver << " theta " << i;
    }
    const SolveReport shooting = RunSolver("ceres-single-shooting", problem, {});
    ASSERT_EQ(shooting.status, SolveStatus::kConverged) << c.name << ": " << shooting.reason;
    for (int i = 0; i < c.theta_true.size(); ++i)
      EXPECT_NEAR(shooting.theta(i), c.theta_true(i), 1e-6 * std::max(c.theta_scale, c.theta_true(i))) << c.name << " theta " << i;
  }
}

TEST(EstimationTasks, NoisyWindowsGiveOneEstimateAcrossSolvers) {
  for (const Case& c : Windows()) {
    const Problem problem = tasks::FindTask(c.name).make({});
    const SolveReport reference = RunSolver("ceres", problem, {});
    ASSERT_EQ(reference.status, SolveStatus::kConverged) << c.name << ": " << reference.reason;
    for (const char* solver : kFullStateSolvers) {
      const SolveReport r = RunSolver(solver, problem, {});
      ASSERT_EQ(r.status, SolveStatus::kConverged) << c.name << " " << solver << ": " << r.reason;
      EXPECT_NEAR(r.cost, reference.cost, 1e-8 * reference.cost) << c.name << " " << solver;
      for (int i = 0; i < c.theta_true.size(); ++i)
        EXPECT_NEAR(r.theta(i), reference.theta(i), 1e-5 * std::max(c.theta_scale, std::abs(reference.theta(i))))
            << c.name << " " << solver << " theta " << i;
      // Noise of σ = 0.01 leaves the estimate within a few per cent of the data's θ.
      for (int i = 0; i < c.theta_true.size(); ++i)
        EXPECT_NEAR(r.theta(i), c.theta_true(i), 0.05 * c.theta_true(i) + 0.02 * c.theta_scale) << c.name << " theta " << i;
    }
  }
}

// The closed-loop window: its data are the scenario's plant run (x_{k+1} = F(x_k, u_k; θ_plant)
// exactly, y − x of σ ≈ 0.01) and the window is the file's last H steps; the full-state solvers
// agree on it at H = 20 (a balanced pole: the prior carries θ) and at H = 200 (the swing-up in
// view: θ within 10 % of the plant's).
TEST(EstimationTasks, ClosedLoopWindowIsTheRunsDataAndSolversAgreeOnIt) {
  std::ifstream in(std::string(OCPBENCH_SOURCE_DIR) + "/data/cartpole_closed_loop.csv");
  ASSERT_TRUE(in);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line[0] == 's') continue;
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) row.push_back(f.empty() ? NAN : std::stod(f));
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), 221u);
  const EstimationWindow w = tasks::MakeCartpoleClosedLoopWindow(20);
  const Vector theta_plant = (Vector(3) << 1.0, 0.4, 0.8).finished();
  double noise2 = 0.0;
  Vector next(4);
  for (size_t k = 0; k < rows.size(); ++k) {
    const Eigen::Map<const Vector> y(&rows[k][2], 4), x(&rows[k][6], 4);
    noise2 += (y - x).squaredNorm();
    if (k + 1 == rows.size()) break;
    w.dynamics[0]->Evaluate(x, Vector::Constant(1, rows[k][1]), theta_plant, next);
    EXPECT_LT((next - Eigen::Map<const Vector>(&rows[k + 1][6], 4)).lpNorm<Eigen::Infinity>(), 1e-12) << "step " << k;
  }
  const double sigma = std::sqrt(noise2 / (4.0 * rows.size()));
  EXPECT_GT(sigma, 0.009);
  EXPECT_LT(sigma, 0.011);
  for (int j = 0; j <= 20; ++j)
    EXPECT_EQ(w.measurements(1, j), rows[200 + j][3]) << j;
  EXPECT_EQ(w.controls(0, 19), rows[219][1]);
  for (int H : {20, 200}) {
    const Problem problem = tasks::FindTask("cartpole_mpc_window").make({H});
    const SolveReport reference = RunSolver("ceres", problem, {});
    ASSERT_EQ(reference.status, SolveStatus::kConverged) << H << ": " << reference.reason;
    for (const char* solver : kFullStateSolvers) {
      const SolveReport r = RunSolver(solver, problem, {});
      ASSERT_EQ(r.status, SolveStatus::kConverged) << H << " " << solver << ": " << r.reason;
      EXPECT_NEAR(r.cost, reference.cost, 1e-8 * reference.cost) << H << " " << solver;
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(r.theta(i), reference.theta(i), 1e-5 * std::max(1.0, std::abs(reference.theta(i))))
            << H << " " << solver << " theta " << i;
    }
    if (H == 200) {
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(reference.theta(i), theta_plant(i), 0.1 * theta_plant(i)) << i;
    }
  }
  EXPECT_THROW(tasks::MakeCartpoleClosedLoopWindow(221), InvalidProblemError);
}

TEST(EstimationTasks, AMalformedDataFileIsNamedByFileLineAndColumn) {
  const std::string path = ::testing::TempDir() + "bad_closed_loop.csv";
  {
    std::ofstream out(path);
    out << "# a comment\nstep,u,y0,y1,y2,y3,x0,x1,x2,x3\n";
    out << "0,0.5,0,3.14,0,0,0,3.14,0,0\n";
    out << "1,0.1,0,3.1x,0,0,0,3.1,0,0\n";
    out << "2,,0,3.0,0,0,0,3.0,0,0\n";
  }
  try {
    tasks::MakeCartpoleClosedLoopWindow(1, Integrator::kRK4, path);
    FAIL() << "a malformed number was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":4: column 4: '3.1x' is not a finite number"), std::string::npos)
        << e.what();
  }
}

// The COPS α-pinene fit as a CLI task: every solver that converges reaches the reference sum of
// squares 19.87216693 (published 19.872). The SQP gets there by Ipopt's acceptable-level rule:
// round-off holds its dual infeasibility at 4.5e-8 (gradients of order 1e6), above 1e-8; Ipopt
// stops there on a tiny search direction, at a point within acceptable_tol.
TEST(EstimationTasks, AlphaPineneReachesTheReferenceFitInEverySolver) {
  const Problem problem = tasks::FindTask("alpha_pinene").make({});
  for (const char* solver : {"pddp", "pddp-gn", "ipopt", "sqp", "ceres", "ceres-single-shooting"}) {
    const SolveReport r = RunSolver(solver, problem, {});
    ASSERT_EQ(r.status, SolveStatus::kConverged) << solver << ": " << r.reason;
    EXPECT_NEAR(2.0 * r.cost, 19.87216693, 2e-5) << solver;
    if (std::string(solver) == "sqp") {
      EXPECT_NE(r.reason.find("acceptable level"), std::string::npos) << r.reason;
    }
  }
}

// The COPS gas-oil and methanol fits: every solver reaches the published sum of squares.
// gas_oil starts where COPS starts (θ = 0, every rate on its bound, the rollout flat at y(0)):
// Ceres' projected steps first stall there; its active-set loop fixes a rate at 0 and must then
// release it again (it had stopped at the fixed rate's optimum, 20 % above, as a failure); tested
// to the published digits. methanol (a rational model, singular where θ2 = θ5 = 0) from COPS'
// θ = 1, to 1e-8: the full-state forms' process weight 1e4 lowers the sum of squares by 3e-7
// relative against the exact model of single shooting.
TEST(EstimationTasks, CopsRateFitsReachThePublishedSumOfSquaresInEverySolver) {
  struct Fit {
    const char* task;
    double published, tolerance;
  };
  for (const Fit& fit : {Fit{"gas_oil", tasks::GasOilConstants{}.published_sum_of_squares, 5e-8},
                         Fit{"methanol", tasks::MethanolConstants{}.published_sum_of_squares, 1e-8}}) {
    const Problem problem = tasks::FindTask(fit.task).make({});
    for (const char* solver : {"pddp", "pddp-gn", "ipopt", "sqp", "ceres", "ceres-single-shooting"}) {
      const SolveReport r = RunSolver(solver, problem, {});
      ASSERT_EQ(r.status, SolveStatus::kConverged) << fit.task << ", " << solver << ": " << r.reason;
      EXPECT_NEAR(2.0 * r.cost, fit.published, fit.tolerance) << fit.task << ", " << solver;
    }
  }
}

// The COPS marine fit (8 stages, 15 rates from θ = 0, x_0 estimated): PDDP, PDDP-GN, Ipopt, the
// SQP and Ceres' single shooting agree, at the continuous optimum that COPS' own discretisation
// extrapolates to (its published 1.97462e7 is that discretisation at 100 intervals, 1.7e-5 below).
// Ceres' full-state form stalls from the flat start; its status must say so.
TEST(EstimationTasks, MarineReachesTheContinuousLimitOfTheCopsFit) {
  const Problem problem = tasks::FindTask("marine").make({});
  const tasks::MarineConstants c;
  for (const char* solver : {"pddp", "pddp-gn", "ipopt", "sqp", "ceres-single-shooting"}) {
    const SolveReport r = RunSolver(solver, problem, {});
    ASSERT_EQ(r.status, SolveStatus::kConverged) << solver << ": " << r.reason;
    EXPECT_NEAR(2e6 * r.cost, c.continuous_sum_of_squares, 2e-7 * c.continuous_sum_of_squares) << solver;
    EXPECT_NEAR(2e6 * r.cost, c.published_sum_of_squares, 2e-5 * c.published_sum_of_squares) << solver;
  }
  const SolveReport ceres = RunSolver("ceres", problem, {});
  if (ceres.status == SolveStatus::kConverged) {
    EXPECT_NEAR(2e6 * ceres.cost, c.continuous_sum_of_squares, 1e-6 * c.continuous_sum_of_squares);
  }
}

// A stiff process weight (1e8) slows Ceres' steps to nothing from θ = 0: it stopped on its
// function tolerance at 2300 × the optimal cost, and MINPACK's per-column cosine, inflated by the
// weight, called that converged. The Gauss-Newton test does not.
TEST(EstimationTasks, AStalledCeresStopOnAStiffWindowIsNotCalledConverged) {
  EstimationWindow w = tasks::MakeGasOilWindow();
  w.process_weight.setConstant(1e8);
  const SolveReport r = CeresEstimator(LeastSquaresForm(w)).Solve();
  const double optimum = tasks::GasOilConstants{}.published_sum_of_squares / 2.0;
  if (r.status == SolveStatus::kConverged) {
    EXPECT_NEAR(r.cost, optimum, 1e-3 * optimum) << r.reason;
  } else {
    EXPECT_GT(r.cost, optimum);
    EXPECT_TRUE(std::isfinite(r.cost));
  }
  std::printf("gas_oil with W_w = 1e8: ceres %s after %d iterations, cost %.6g (optimum %.6g)\n",
              SolveStatusName(r.status).c_str(), r.iterations, r.cost, optimum);
}

// An unstable model: the pendulum released near upright (e-folding time 0.32 s) under the
// window's known torque over 4 s, from a θ guess far off, so the rollout of the guess leaves the
// data within a second.
// Started from the measurements, every full-state solver converges to one fit, near the
// data's θ; the start is the measured trajectory for all of them (the shooting form's w makes
// its rollout that trajectory).
TEST(EstimationTasks, AnUnstableWindowStartedFromItsMeasurements) {
  tasks::EstimationWindowOptions o;
  o.horizon = 80;
  EstimationWindow w = tasks::MakePendulumWindow(o);
  const int H = static_cast<int>(w.controls.cols());
  Matrix X(2, H + 1);
  X.col(0) << 3.0, 0.0;
  const Vector theta_true = (Vector(3) << 1.0, 1.0, 0.1).finished();
  for (int t = 0; t < H; ++t) w.dynamics[t]->Evaluate(X.col(t), w.controls.col(t), theta_true, X.col(t + 1));
  std::mt19937 rng(3);
  std::normal_distribution<double> gauss(0.0, 1.0);
  w.measurements = X + 0.01 * Matrix::NullaryExpr(2, H + 1, [&] { return gauss(rng); });
  w.theta_guess << 3.0, 0.4, 1.0;
  w.x0_guess = w.measurements.col(0);
  w.start_from_measurements = true;
  const LeastSquaresForm form(w);
  const Matrix start = form.StartStates();
  EXPECT_EQ(start, w.measurements);
  const Problem problem = form.ShootingProblem();
  EXPECT_LT((problem.initial_states() - w.measurements).norm(), 1e-12);
  const SolveReport reference = RunSolver("ceres", problem, {});
  ASSERT_EQ(reference.status, SolveStatus::kConverged) << reference.reason;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(reference.theta(i), theta_true(i), 0.05) << "theta " << i;
  for (const char* solver : kFullStateSolvers) {
    const SolveReport r = RunSolver(solver, problem, {});
    ASSERT_EQ(r.status, SolveStatus::kConverged) << solver << ": " << r.reason;
    EXPECT_NEAR(r.cost, reference.cost, 1e-7 * reference.cost) << solver;
    std::printf("unstable window from the measurements: %-8s %3d iterations, cost %.10g\n", solver, r.iterations, r.cost);
  }
  // From the rollout of the guess instead (what the window did before), for the record.
  w.start_from_measurements = false;
  const Problem from_rollout = LeastSquaresForm(w).ShootingProblem();
  for (const char* solver : kFullStateSolvers) {
    const SolveReport r = RunSolver(solver, from_rollout, {});
    std::printf("unstable window from the rollout:      %-8s %s, %d iterations, cost %.10g\n", solver,
                SolveStatusName(r.status).c_str(), r.iterations, r.cost);
  }
}

TEST(EstimationTasks, CeresTakesWindowsOnlyAndChecksItsSettings) {
  const SolveReport r = RunSolver("ceres", tasks::FindTask("pendulum").make({}), {});
  EXPECT_EQ(r.status, SolveStatus::kInvalidProblem);
  EXPECT_NE(r.reason.find("estimation windows only"), std::string::npos) << r.reason;
  EXPECT_THROW(ValidateSolverSettings("ceres", {{"jacobians", "analytic"}}), std::invalid_argument);
  EXPECT_THROW(ValidateSolverSettings("ceres", {{"linear_solver", "magic"}}), std::invalid_argument);
  EXPECT_THROW(ValidateSolverSettings("ceres-single-shooting", {{"jacobians", "numeric"}}), std::invalid_argument);
  EXPECT_NO_THROW(ValidateSolverSettings("ceres", {{"jacobians", "numeric"}, {"linear_solver", "dense_qr"}}));
  const Problem window = tasks::FindTask("pendulum_window").make({});
  const SolveReport numeric = RunSolver("ceres", window, {{"jacobians", "numeric"}});
  const SolveReport model = RunSolver("ceres", window, {});
  ASSERT_EQ(numeric.status, SolveStatus::kConverged) << numeric.reason;
  EXPECT_NEAR(numeric.cost, model.cost, 1e-8 * model.cost);
}

}  // namespace
}  // namespace ocp
