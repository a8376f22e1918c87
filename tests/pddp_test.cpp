// The DDP family against independent answers: the Riccati solution, its own np = 0 special
// case, finite differences at the optimum, parameter recovery from noiseless data, swing-ups.
#include "ddp/pddp_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <cmath>
#include <limits>

#include "ocp/autodiff.h"
#include "ocp/kkt_residual.h"
#include "estimation_fixtures.h"
#include "ocp/shooting_form.h"
#include "problems/brachistochrone.h"
#include "problems/cartpole.h"
#include "problems/lqr.h"
#include "problems/pendulum.h"
#include "problems/quadratic_costs.h"
#include "problems/registry.h"
#include "problems/switched_lq.h"
#include "sqp/sqp_solver.h"

namespace ocp {
namespace {

PddpOptions Ddp(PddpOptions::SecondOrder order = PddpOptions::SecondOrder::kFull) {
  PddpOptions o;
  o.second_order = order;
  o.optimize_parameters = false;
  return o;
}

// Finite-horizon Riccati recursion for the lqr task: ℓ = ½Δt(xᵀQx + uᵀRu), Φ = ½xᵀQ_f x.
struct RiccatiSolution {
  double cost;
  Matrix U;
};
RiccatiSolution SolveRiccati(const Problem& p) {
  const double dt = p.time_step(), m = p.nominal_theta()[0];
  Matrix A = Matrix::Identity(4, 4);
  A.topRightCorner(2, 2) = dt * Matrix::Identity(2, 2);
  Matrix B(4, 2);
  B << 0.5 * dt * dt / m * Matrix::Identity(2, 2), dt / m * Matrix::Identity(2, 2);
  const Matrix Q = dt * Vector((Vector(4) << 1.0, 1.0, 0.1, 0.1).finished()).asDiagonal();
  const Matrix R = dt * 0.1 * Matrix::Identity(2, 2);
  Matrix P = Vector((Vector(4) << 100.0, 100.0, 10.0, 10.0).finished()).asDiagonal();
  std::vector<Matrix> K(p.horizon());
  for (int t = p.horizon() - 1; t >= 0; --t) {
    K[t] = (R + B.transpose() * P * B).ldlt().solve(B.transpose() * P * A);
    P = Q + A.transpose() * P * (A - B * K[t]);
    P = 0.5 * (P + P.transpose()).eval();
  }
  Vector x0(4);
  p.InitialState(p.nominal_theta(), x0);
  RiccatiSolution s{0.5 * x0.dot(P * x0), Matrix(2, p.horizon())};
  Vector x = x0;
  for (int t = 0; t < p.horizon(); ++t) {
    s.U.col(t) = -K[t] * x;
    x = A * x + B * s.U.col(t);
  }
  return s;
}

TEST(Pddp, LqrConvergesInOneIterationToRiccati) {
  const Problem p = tasks::MakeLqr();
  const RiccatiSolution riccati = SolveRiccati(p);
  for (auto order : {PddpOptions::SecondOrder::kFull, PddpOptions::SecondOrder::kGaussNewton}) {
    PddpSolver solver(p, Ddp(order));
    const SolveReport r = solver.Solve();
    SCOPED_TRACE(r.FullReport());
    EXPECT_EQ(r.status, SolveStatus::kConverged);
    EXPECT_EQ(r.iterations, 1);
    EXPECT_NEAR(r.cost, riccati.cost, 1e-10 * riccati.cost);
    EXPECT_LT((r.controls - riccati.U).cwiseAbs().maxCoeff(), 1e-10 * riccati.U.cwiseAbs().maxCoeff());
  }
}

// The cartpole with θ baked in: np = 0.
struct CartpoleWithoutParameters {
  static constexpr int kNx = 4, kNu = 1, kNp = 0;
  template <class T>
  void operator()(const T* x, const T* u, const T*, T* xdot) const {
    const T p[3] = {T(1.0), T(0.1), T(0.5)};
    tasks::CartpoleDynamics{}(x, u, p, xdot);
  }
};

TEST(Pddp, WithoutParametersGivesTheSameIteratesAsDdp) {
  const Problem with = tasks::MakeCartpole();
  ProblemDefinition def = with.definition();
  const int T = with.horizon();
  tasks::DiagonalQuadraticStageCost<4, 1, 0> stage;
  stage.q = {1.0, 1.0, 0.1, 0.1};
  stage.r = {0.01};
  stage.dt = with.time_step();
  tasks::DiagonalQuadraticTerminalCost<4, 0> terminal;
  terminal.q = {100.0, 100.0, 10.0, 10.0};
  def.stages.assign(T, Stage{MakeDiscretizedDynamics(CartpoleWithoutParameters{}, Integrator::kRK4, with.time_step()),
                             MakeAutoDiffStageCost(stage)});
  def.terminal_cost = MakeAutoDiffTerminalCost(terminal);
  def.theta.resize(0);
  def.parameter_names.clear();  // the cart-pole's three, for a problem with none
  def.theta_bounds = Bounds();
  const Problem without(def);

  PddpOptions pddp;  // optimise parameters: there are none
  const SolveReport a = PddpSolver(without, pddp).Solve();
  const SolveReport b = PddpSolver(with, Ddp()).Solve();
  ASSERT_EQ(a.history.size(), b.history.size());
  for (size_t i = 0; i < a.history.size(); ++i) {
    EXPECT_NEAR(a.history[i].cost, b.history[i].cost, 1e-12 * std::abs(b.history[i].cost)) << "iteration " << i;
    EXPECT_EQ(a.history[i].step, b.history[i].step);
  }
  EXPECT_EQ(a.status, b.status);
}

// Checks the swing-up reached the target: terminal state close to it, bounds respected.
void ExpectSwingUp(const std::string& task, const Vector& target, double tolerance) {
  const Problem p = tasks::FindTask(task).make({});
  const SolveReport r = PddpSolver(p, Ddp()).Solve();
  SCOPED_TRACE(task + "\n" + r.FullReport());
  ASSERT_TRUE(r.usable());
  EXPECT_EQ(r.status, SolveStatus::kConverged);
  EXPECT_LT((r.states.col(p.horizon()) - target).cwiseAbs().maxCoeff(), tolerance);
  EXPECT_LE(r.max_bound_violation, 0.0);
  EXPECT_LT(r.cost, 0.5 * r.initial_cost);
}

TEST(Pddp, PendulumSwingsUpWithBoundedTorque) {
  ExpectSwingUp("pendulum", (Vector(2) << M_PI, 0.0).finished(), 0.05);
}
TEST(Pddp, CartpoleSwingsUpWithBoundedForce) {
  ExpectSwingUp("cartpole", Vector::Zero(4), 0.1);
}
TEST(Pddp, AcrobotSwingsUpWithBoundedTorque) {
  ExpectSwingUp("acrobot", (Vector(4) << M_PI, 0.0, 0.0, 0.0).finished(), 0.1);
}

TEST(Pddp, FullSecondOrderAndGaussNewtonReachTheSameOptimum) {
  for (const std::string task : {"pendulum", "cartpole", "quadrotor"}) {
    const Problem p = tasks::FindTask(task).make({});
    const SolveReport full = PddpSolver(p, Ddp(PddpOptions::SecondOrder::kFull)).Solve();
    const SolveReport gn = PddpSolver(p, Ddp(PddpOptions::SecondOrder::kGaussNewton)).Solve();
    ASSERT_EQ(full.status, SolveStatus::kConverged) << full.FullReport();
    ASSERT_EQ(gn.status, SolveStatus::kConverged) << gn.FullReport();
    EXPECT_NEAR(full.cost, gn.cost, 1e-7 * full.cost) << task;
    RecordProperty(task + "_ddp_iterations", full.iterations);
    RecordProperty(task + "_ilqr_iterations", gn.iterations);
    std::printf("%s: DDP %d iterations, iLQR %d iterations\n", task.c_str(), full.iterations, gn.iterations);
  }
}

// Estimation as PDDP (tests/estimation_fixtures.h): (U, θ) = (u_meas, θ_true) is the exact optimum.
using testing_fixtures::PendulumEstimation;

TEST(Pddp, RecoversPendulumParametersFromNoiselessStates) {
  const Vector theta_true = (Vector(3) << 1.0, 1.0, 0.1).finished();
  const Vector theta_guess = (Vector(3) << 1.4, 0.8, 0.3).finished();
  const Problem p = PendulumEstimation(theta_true, theta_guess, 80, 0.05);
  for (auto order : {PddpOptions::SecondOrder::kFull, PddpOptions::SecondOrder::kGaussNewton}) {
    PddpOptions o;
    o.second_order = order;
    const SolveReport r = PddpSolver(p, o).Solve();
    SCOPED_TRACE(r.FullReport());
    EXPECT_EQ(r.status, SolveStatus::kConverged);
    EXPECT_LT(((r.theta - theta_true).array() / theta_true.array()).abs().maxCoeff(), 1e-6);
    std::printf("%s: theta = (%.9f, %.9f, %.9f) in %d iterations\n", r.solver.c_str(), r.theta[0], r.theta[1],
                r.theta[2], r.iterations);
  }
}

TEST(Pddp, OptimumIsStationaryByFiniteDifferencesAndThetaPerturbationsDoNotHelp) {
  // A wrong-data estimation (guess and data disagree with the model) so that the optimum has a
  // non-zero cost and an interior θ.
  const Vector theta_true = (Vector(3) << 1.0, 1.0, 0.1).finished();
  Problem p = PendulumEstimation(theta_true, theta_true, 60, 0.05);
  ProblemDefinition def = p.definition();
  def.x0[0] += 0.05;  // the window starts off the data: no exact fit exists
  p = Problem(def);
  PddpOptions o;
  o.gradient_tolerance = 1e-10;
  const SolveReport r = PddpSolver(p, o).Solve();
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.FullReport();
  ASSERT_GT(r.cost, 1e-6);
  const ShootingForm form(p);
  auto J = [&](const Matrix& U, const Vector& th) {
    Matrix X;
    form.Rollout(U, th, X);
    return form.Cost(X, U, th);
  };
  for (int j = 0; j < 3; ++j) {
    const double h = 1e-6;
    Vector tp = r.theta, tm = r.theta;
    tp[j] += h;
    tm[j] -= h;
    const double g = (J(r.controls, tp) - J(r.controls, tm)) / (2 * h);
    EXPECT_LT(std::abs(g), 1e-6 * std::max(1.0, r.cost)) << "dJ/dtheta_" << j;
    for (double delta : {-1e-3, 1e-3}) {
      Vector th = r.theta;
      th[j] += delta;
      EXPECT_GE(J(r.controls, th), r.cost - 1e-12 * r.cost) << "theta_" << j << " + " << delta;
    }
  }
  for (int t = 0; t < p.horizon(); t += 7) {
    const double h = 1e-6;
    Matrix Up = r.controls, Um = r.controls;
    Up(0, t) += h;
    Um(0, t) -= h;
    EXPECT_LT(std::abs((J(Up, r.theta) - J(Um, r.theta)) / (2 * h)), 1e-6 * std::max(1.0, r.cost)) << "t = " << t;
  }
}

TEST(Pddp, BrachistochroneFinalTimeConvergesWithTheDiscretisation) {
  const double reference = tasks::BrachistochroneConstants::OptimalFinalTime();
  EXPECT_NEAR(reference, 0.3124801307, 1e-10);
  double previous_error = INFINITY;
  for (int T : {20, 40, 80, 160}) {
    const SolveReport r = PddpSolver(tasks::MakeBrachistochrone({T})).Solve();
    ASSERT_EQ(r.status, SolveStatus::kConverged) << r.FullReport();
    const double error = std::abs(r.theta[0] - reference);
    std::printf("brachistochrone T=%d: t_f = %.10f, error %.2e, %d iterations\n", T, r.theta[0], error, r.iterations);
    EXPECT_LT(error, previous_error / 3.0) << "T = " << T;  // O(1/T²) with piecewise-constant controls
    EXPECT_NEAR(r.states(0, T), 1.0, 1e-6);                 // the penalty holds x(t_f) = 1
    previous_error = error;
  }
  EXPECT_LT(previous_error, 2e-6);
}

// Cartpole estimation as PDDP: θ = (m_c, m_p, l) from noiseless states under known forces.
TEST(Pddp, RecoversCartpoleParametersFromNoiselessStates) {
  const Vector theta_true = (Vector(3) << 1.0, 0.1, 0.5).finished();
  const Problem p = testing_fixtures::CartpoleEstimation(theta_true, (Vector(3) << 1.3, 0.15, 0.4).finished());
  const SolveReport r = PddpSolver(p).Solve();
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.FullReport();
  EXPECT_LT(((r.theta - theta_true).array() / theta_true.array()).abs().maxCoeff(), 1e-6)
      << r.theta.transpose();
}

// x_0 = x_0(θ): θ = (b, φ_0) estimates the pendulum's damping and its unknown first angle.
struct PendulumFirstAngle {
  static constexpr int kNx = 2, kNp = 2;
  template <class T>
  void operator()(const T* p, T* x0) const {
    x0[0] = p[1];
    x0[1] = T(0.0);
  }
};
struct PendulumWithDamping {
  static constexpr int kNx = 2, kNu = 1, kNp = 2;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    const T full[3] = {T(1.0), T(1.0), p[0]};
    tasks::PendulumDynamics{}(x, u, full, xdot);
  }
};

TEST(Pddp, EstimatesAParametricInitialState) {
  const int T = 60;
  const double dt = 0.05;
  const Vector theta_true = Eigen::Vector2d(0.2, 0.7);
  const auto dynamics = MakeDiscretizedDynamics(PendulumWithDamping{}, Integrator::kRK4, dt);
  Matrix X(2, T + 1), U = Matrix::Zero(1, T);
  X.col(0) << theta_true[1], 0.0;
  for (int t = 0; t < T; ++t) dynamics->Evaluate(X.col(t), U.col(t), theta_true, X.col(t + 1));
  ProblemDefinition def;
  for (int t = 0; t < T; ++t) {
    tasks::DiagonalQuadraticStageCost<2, 1, 2> cost;
    cost.q = {100.0, 10.0};
    cost.r = {10.0};
    cost.x_ref = {X(0, t), X(1, t)};
    def.stages.push_back({dynamics, MakeAutoDiffStageCost(cost)});
  }
  tasks::DiagonalQuadraticTerminalCost<2, 2> terminal;
  terminal.x_ref = {X(0, T), X(1, T)};
  def.terminal_cost = MakeAutoDiffTerminalCost(terminal);
  def.initial_state = MakeAutoDiffInitialState(PendulumFirstAngle{});
  def.theta = (Vector(2) << 0.5, 0.3).finished();
  for (auto order : {PddpOptions::SecondOrder::kFull, PddpOptions::SecondOrder::kGaussNewton}) {
    PddpOptions o;
    o.second_order = order;
    const SolveReport r = PddpSolver(Problem(def), o).Solve();
    ASSERT_EQ(r.status, SolveStatus::kConverged) << r.FullReport();
    EXPECT_LT((r.theta - theta_true).cwiseAbs().maxCoeff(), 1e-7) << r.theta.transpose();
    EXPECT_NEAR(r.states(0, 0), theta_true[1], 1e-7);
  }
}

TEST(Pddp, WarmStartFromTheOptimumStopsAtOnce) {
  const Problem p = tasks::MakePendulum();
  PddpSolver solver(p, Ddp());
  const SolveReport cold = solver.Solve();
  ASSERT_EQ(cold.status, SolveStatus::kConverged);
  const SolveReport warm = solver.Solve(cold.controls, cold.theta);
  EXPECT_EQ(warm.status, SolveStatus::kConverged);
  EXPECT_LE(warm.iterations, 1);
  EXPECT_NEAR(warm.cost, cold.cost, 1e-12 * cold.cost);
}

TEST(Pddp, HeavilyRegularisedFullStepsAreComparedWithGaussNewtonSteps) {
  // The cart-pole swing-up's full Q_uu is indefinite far from the optimum and needs μ ~ 0.1
  // against Q_uu ~ 0.3: a damped gradient step. Line-searching the Gauss-Newton step beside it
  // and keeping the lower J reaches the same optimum in fewer iterations (measured 252 -> 162);
  // on the brachistochrone the Gauss-Newton steps lose and the solve is the full terms' own.
  struct Case { Problem problem; bool gauss_newton_wins; };
  for (const Case& c : {Case{tasks::MakeCartpole(), true}, Case{tasks::MakeBrachistochrone(), false}}) {
    PddpOptions alone = Ddp();
    alone.gauss_newton_regularization = std::numeric_limits<double>::infinity();
    const SolveReport reference = PddpSolver(c.problem, alone).Solve();
    const SolveReport r = PddpSolver(c.problem, Ddp()).Solve();
    ASSERT_EQ(reference.status, SolveStatus::kConverged) << reference.reason;
    ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
    EXPECT_NEAR(r.cost, reference.cost, 1e-8 * reference.cost);
    if (c.gauss_newton_wins) {
      EXPECT_GT(r.fallback_iterations, 0);
      EXPECT_LT(r.iterations, reference.iterations);
    } else {
      EXPECT_LE(r.iterations, reference.iterations + 2);
    }
  }
}

TEST(Pddp, RegularisationIsTheLeastRungOfTheLadderThatPasses) {
  // One stage, no terminal cost, a concave control cost: Q_uu = Δt r = q_uu I, so the backward
  // pass passes at μ exactly when q_uu + μ > 0. The search for μ (galloping and bisection over
  // the ladder μ_1 = min_regularization, μ_{k+1} = 10 μ_k) must land on the rung a one-by-one
  // ramp finds, and report a failure past max_regularization.
  for (const double q_uu : {-5e-3, -5e-7, -0.5, -3e4, -5e10}) {
    ProblemDefinition def = tasks::MakeLqr({1}).definition();
    tasks::DiagonalQuadraticStageCost<4, 2, 1> stage;
    stage.dt = def.time_step;
    stage.r = {q_uu / stage.dt, q_uu / stage.dt};
    stage.u_ref = {0.1, 0.1};  // u = 0 is not stationary
    def.stages[0].cost = MakeAutoDiffStageCost(stage);
    def.terminal_cost = MakeAutoDiffTerminalCost(tasks::DiagonalQuadraticTerminalCost<4, 1>{});
    def.control_bounds = Bounds::Box(Vector::Constant(2, -1.0), Vector::Constant(2, 1.0));
    const Problem p(def);
    const PddpOptions o = Ddp();
    const SolveReport r = PddpSolver(p, o).Solve();
    double expected = o.min_regularization;  // the one-by-one ramp
    while (!(q_uu + expected > 0.0) && expected <= o.max_regularization) expected *= o.regularization_factor;
    if (expected > o.max_regularization) {
      EXPECT_EQ(r.status, SolveStatus::kNumericalFailure) << q_uu << ": " << r.reason;
      continue;
    }
    ASSERT_GE(r.history.size(), 2u) << q_uu << ": " << r.reason;
    EXPECT_EQ(r.history[1].regularization, expected) << q_uu;
    EXPECT_EQ(r.controls.cwiseAbs().minCoeff(), 1.0) << q_uu << ": a concave cost drives u to its bounds";
  }
}

// The open-loop projected gradient ∇_U J, ∇_θ J at (U, θ) (ShootingForm's, the NLopt baselines').
double OpenLoopGradient(const Problem& p, const SolveReport& r) {
  const ShootingForm shooting(p);
  Matrix gU;
  Vector gtheta;
  shooting.ReducedGradient(r.controls, r.theta, gU, gtheta);
  return shooting.ProjectedGradientNorm(r.controls, r.theta, gU, gtheta, true);
}

TEST(Pddp, StopsOnAnUnstableRolloutAreKktPoints) {
  // The cart-pole with θ free drives θ to its lower bounds (a 5 cm pole), where single-shooting
  // sensitivities grow like e^30 over the horizon: at the solution the open-loop gradient stays
  // at 10-20. The stopping gradient, the smaller of it and the gradient in the coordinates of
  // the last gains, does not; and with
  // the gradient test out of the way (gradient_tolerance 1e-20) the iteration ends on the other
  // stops — the Newton decrement, or no decrease above round-off, re-examined at μ = 0 and,
  // for Gauss-Newton's model, certified by the transcription's KKT error. (Before the stop was
  // re-examined, μ was whatever the last failures left, 1e-11 .. 1e-10, and such a stop had been
  // a numerical failure at a KKT point.) Every stop is checked independently: the SQP, started
  // at PDDP's point, confirms it in a few iterations at the same cost.
  const Problem p = tasks::MakeCartpole({100});
  struct Case { const char* name; PddpOptions::SecondOrder order; bool multiple; };
  for (const Case c : {Case{"pddp-gn-ms", PddpOptions::SecondOrder::kGaussNewton, true},
                       Case{"pddp", PddpOptions::SecondOrder::kFull, false}}) {
    for (double gradient_tolerance : {PddpOptions{}.gradient_tolerance, 1e-20}) {
      SCOPED_TRACE(std::string(c.name) + (gradient_tolerance > 1e-12 ? " (gradient test)" : " (other stops)"));
      PddpOptions o;
      o.second_order = c.order;
      o.multiple_shooting = c.multiple;
      o.max_iterations = 3000;
      o.gradient_tolerance = gradient_tolerance;
      const SolveReport r = PddpSolver(p, o).Solve();
      ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
      EXPECT_GT(OpenLoopGradient(p, r), 1.0) << "the case this test is about (open-loop gradient not small)";
      if (gradient_tolerance > 1e-12) {
        EXPECT_NE(r.reason.find("projected gradient"), std::string::npos) << r.reason;
        EXPECT_LE(r.stationarity, gradient_tolerance * std::max(1.0, std::abs(r.cost)));
      } else {
        EXPECT_EQ(r.reason.find("<= gradient_tolerance"), std::string::npos) << r.reason;
      }
      const SolveReport kkt = SqpSolver(p).Solve(r.controls, r.theta, r.states);
      ASSERT_EQ(kkt.status, SolveStatus::kConverged) << kkt.reason;
      EXPECT_LE(kkt.iterations, 20);
      EXPECT_NEAR(kkt.cost, r.cost, 1e-7 * r.cost);
    }
  }
}

TEST(Pddp, AGaussNewtonRoundOffStopIsJudgedByTheTranscriptionsKktError) {
  // The brachistochrone at T = 80: PDDP-GN reaches the optimum (the SQP's J to 1e-9) and stops
  // where no decrease above round-off is predicted, its projected gradient 2.7e-4 (the terminal
  // penalty's w = 1e6 scales it), which the Gauss-Newton model cannot judge: that had been a
  // numerical failure at a correct answer. The transcription's KKT error there is 5.6e-7.
  const Problem p = tasks::MakeBrachistochrone({80});
  PddpOptions o;
  o.second_order = PddpOptions::SecondOrder::kGaussNewton;
  const SolveReport r = PddpSolver(p, o).Solve();
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
  EXPECT_NE(r.reason.find("KKT error"), std::string::npos) << r.reason;
  EXPECT_GT(r.stationarity, 1e-5) << "the case this test is about (gradient not small)";
  const SolveReport sqp = SqpSolver(p).Solve();
  ASSERT_EQ(sqp.status, SolveStatus::kConverged) << sqp.reason;
  EXPECT_NEAR(r.cost, sqp.cost, 1e-8 * sqp.cost);
  // A tighter certificate than the point offers: a failure, which says how far it is.
  o.kkt_certification_tolerance = 1e-8;
  const SolveReport strict = PddpSolver(p, o).Solve();
  EXPECT_EQ(strict.status, SolveStatus::kNumericalFailure) << strict.reason;
  EXPECT_NE(strict.reason.find("the transcription's KKT error"), std::string::npos) << strict.reason;
  o.kkt_certification_tolerance = -1.0;
  EXPECT_EQ(PddpSolver(p, o).Solve().status, SolveStatus::kInvalidOptions);
}

TEST(Pddp, AGaussNewtonModelAtRoundOffIsNeverTakenForTheExactNewtonOne) {
  // The closed-loop cart-pole window at H = 50: PDDP-GN ends at the optimum's J to 10 digits
  // where its model predicts no decrease above round-off (1.2e-14) at μ = 0. With μ = 0 the
  // stop had been read as the exact Newton model's ("acceptable") although the model is
  // Gauss-Newton's; the transcription's KKT error there is 2.4e-6, above
  // kkt_certification_tolerance. The stop goes to the KKT check, and the status follows it.
  // (Its projected gradient there, 6.5e-6 — 0.046 open-loop — is within √gradient_tolerance · |J|
  // of the default tolerance, which makes the stop acceptable by the gradient alone; so the test
  // tightens the tolerance until only the model could accept it.)
  const Problem p = tasks::FindTask("cartpole_mpc_window").make({50});
  PddpOptions o;
  o.second_order = PddpOptions::SecondOrder::kGaussNewton;
  o.gradient_tolerance = 1e-14;
  const SolveReport r = PddpSolver(p, o).Solve();
  ASSERT_GT(r.stationarity, std::sqrt(o.gradient_tolerance) * std::abs(r.cost)) << "the case this test is about";
  ASSERT_NE(r.reason.find("no decrease above round-off"), std::string::npos) << "the case this test is about: " << r.reason;
  EXPECT_NE(r.reason.find("the transcription's KKT error"), std::string::npos) << r.reason;
  KktResidualOptions ko;
  const KktResidual k = ComputeKktResidual(TranscriptionForm(p), r.states, r.controls, r.theta, ko);
  ASSERT_TRUE(k.computed) << k.reason;
  EXPECT_EQ(r.status == SolveStatus::kConverged, k.error <= o.kkt_certification_tolerance)
      << SolveStatusName(r.status) << " with KKT error " << k.error << ": " << r.reason;
}

TEST(Pddp, TheStopOnTheParameterFreeAcrobotIsALocalOptimum) {
  // The acrobot with its masses and lengths free: PDDP stops at J = 9.6958, θ = (10, 0.1, 0.103,
  // 2.04), where the rollout amplifies a control perturbation so much that a central difference
  // of J does not settle between h = 1e-4 and 1e-8, and the open-loop projected gradient reads
  // 24.7. It had stopped there by the Newton decrement (2.8e-22); the gradient in the
  // coordinates of the last gains is round-off there (5e-12), so it now stops by that. Ipopt
  // from the task's guess ends elsewhere (J = 5.819, a discretisation artefact), so the stop was
  // suspected of being a false "converged". It is not: the SQP started at PDDP's point confirms
  // it in a few iterations, and the independent check reads it as a KKT point.
  const Problem p = tasks::FindTask("acrobot").make({100});
  const SolveReport r = PddpSolver(p).Solve();
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
  EXPECT_GT(OpenLoopGradient(p, r), 1.0) << "the case this test is about (open-loop gradient not small)";
  EXPECT_LE(r.stationarity, PddpOptions{}.gradient_tolerance * std::max(1.0, std::abs(r.cost)));
  const SolveReport sqp = SqpSolver(p).Solve(r.controls, r.theta, r.states);
  ASSERT_EQ(sqp.status, SolveStatus::kConverged) << sqp.reason;
  EXPECT_LE(sqp.iterations, 20);
  EXPECT_NEAR(sqp.cost, r.cost, 1e-8 * r.cost);
  EXPECT_LT((sqp.theta - r.theta).cwiseAbs().maxCoeff(), 1e-6);
  const KktResidual kkt = ComputeKktResidual(TranscriptionForm(p), r.states, r.controls, r.theta);
  ASSERT_TRUE(kkt.computed) << kkt.reason;
  EXPECT_LT(kkt.error, 1e-8);
}

TEST(Pddp, InvalidOptionsAndGuessesBecomeStatuses) {
  const Problem p = tasks::MakePendulum({20});
  PddpOptions bad;
  bad.armijo = 2.0;
  SolveReport r = PddpSolver(p, bad).Solve();
  EXPECT_EQ(r.status, SolveStatus::kInvalidOptions);
  EXPECT_NE(r.reason.find("armijo"), std::string::npos);
  PddpOptions infinite;
  infinite.gradient_tolerance = INFINITY;
  r = PddpSolver(p, infinite).Solve();
  EXPECT_EQ(r.status, SolveStatus::kInvalidOptions);
  EXPECT_NE(r.reason.find("gradient_tolerance"), std::string::npos) << r.reason;
  PddpOptions sweeps;
  sweeps.active_set_sweeps = -2;
  r = PddpSolver(p, sweeps).Solve();
  EXPECT_EQ(r.status, SolveStatus::kInvalidOptions);
  EXPECT_NE(r.reason.find("active_set_sweeps"), std::string::npos) << r.reason;
  PddpOptions refinement;
  refinement.min_regularization_factor = 20.0;  // above regularization_factor
  r = PddpSolver(p, refinement).Solve();
  EXPECT_EQ(r.status, SolveStatus::kInvalidOptions);
  EXPECT_NE(r.reason.find("min_regularization_factor"), std::string::npos) << r.reason;
  PddpOptions steps;
  steps.regularization_increase_step = 0.6;  // above regularization_decrease_step
  r = PddpSolver(p, steps).Solve();
  EXPECT_EQ(r.status, SolveStatus::kInvalidOptions);
  EXPECT_NE(r.reason.find("regularization_increase_step"), std::string::npos) << r.reason;
  r = PddpSolver(p).Solve(Matrix::Constant(1, 20, NAN), p.nominal_theta());
  EXPECT_EQ(r.status, SolveStatus::kInvalidProblem);
  r = PddpSolver(p).Solve(Matrix::Zero(2, 20), p.nominal_theta());
  EXPECT_EQ(r.status, SolveStatus::kInvalidProblem);
}

TEST(Pddp, DivergingInitialRolloutIsReportedNotPropagated) {
  // A pendulum with an absurd initial torque sequence on an unbounded problem overflows.
  ProblemDefinition def = tasks::MakePendulum({50}).definition();
  def.control_bounds = Bounds();
  def.stage_control_bounds.clear();
  def.initial_controls = Matrix::Constant(1, 50, 1e300);
  const SolveReport r = PddpSolver(Problem(def), Ddp()).Solve();
  EXPECT_EQ(r.status, SolveStatus::kDiverged);
  EXPECT_FALSE(r.usable());
}

}  // namespace
}  // namespace ocp

namespace ocp {
namespace {

// Xu & Antsaklis switched LQ (OCS2 EXP0): the switching time as θ; PDDP (full second order:
// the running cost is a state, so Q_uu comes from V'_x·F_uu) against the published optimum.
TEST(Pddp, SwitchedLqReachesThePublishedSwitchingTime) {
  const tasks::SwitchedLqConstants c;
  const SolveReport r = PddpSolver(tasks::MakeSwitchedLq({200})).Solve();
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.FullReport();
  std::printf("switched_lq T=200: t1 = %.6f (published %.5f), J = %.6f (published %.4f), %d iterations\n", r.theta[0],
              c.reference_switch_time, r.cost, c.reference_cost, r.iterations);
  EXPECT_NEAR(r.theta[0], c.reference_switch_time, 1e-3);
  EXPECT_NEAR(r.cost, c.reference_cost, 1e-3 * c.reference_cost);
}

// min_regularization_factor takes μ off the ladder 10^k · min_regularization where its
// direction reverses, and the solve reaches the same optimum (switched_lq's PDDP-GN, whose μ
// moves both ways along the solve).
TEST(Pddp, RefinedRegularizationLeavesTheLadderAndReachesTheSameOptimum) {
  const Problem p = tasks::MakeSwitchedLq({200});
  PddpOptions o;
  o.second_order = PddpOptions::SecondOrder::kGaussNewton;
  auto rungs_left = [&](const SolveReport& r) {
    int off = 0;
    for (const IterationRecord& h : r.history) {
      if (h.regularization == 0.0) continue;
      const double rung = std::log10(h.regularization / o.min_regularization);
      if (std::abs(rung - std::round(rung)) > 1e-6) ++off;
    }
    return off;
  };
  const SolveReport fixed = PddpSolver(p, o).Solve();
  ASSERT_EQ(fixed.status, SolveStatus::kConverged) << fixed.reason;
  EXPECT_EQ(rungs_left(fixed), 0) << "a fixed factor keeps μ on its ladder";
  o.min_regularization_factor = std::sqrt(10.0);
  const SolveReport refined = PddpSolver(p, o).Solve();
  ASSERT_EQ(refined.status, SolveStatus::kConverged) << refined.reason;
  EXPECT_GT(rungs_left(refined), 0) << "the option changed nothing";
  EXPECT_NEAR(refined.cost, fixed.cost, 1e-8 * fixed.cost);
  EXPECT_NEAR(refined.theta[0], fixed.theta[0], 1e-5);
}

// Derivatives on two threads change nothing: every stage is evaluated by the same code on one
// thread or another, so the iterates are identical (to the last bit, asserted to 1e-14).
TEST(Pddp, TwoDerivativeThreadsGiveTheSameSolve) {
  struct Case {
    const char* task;
    bool optimize_parameters;
    PddpOptions::SecondOrder order;
  };
  for (const Case& c : {Case{"cartpole", false, PddpOptions::SecondOrder::kFull},
                        Case{"quadrotor", false, PddpOptions::SecondOrder::kGaussNewton},
                        Case{"cartpole_estimation", true, PddpOptions::SecondOrder::kFull}}) {
    SCOPED_TRACE(c.task);
    const Problem problem = tasks::FindTask(c.task).make({});
    PddpOptions options;
    options.optimize_parameters = c.optimize_parameters;
    options.second_order = c.order;
    options.max_iterations = 30;
    const SolveReport one = PddpSolver(problem, options).Solve();
    options.threads = 2;
    const SolveReport two = PddpSolver(problem, options).Solve();
    ASSERT_TRUE(one.usable()) << one.FullReport();
    EXPECT_EQ(one.status, two.status);
    EXPECT_EQ(one.iterations, two.iterations);
    EXPECT_NEAR(one.cost, two.cost, 1e-14 * std::abs(one.cost));
    EXPECT_LE((one.controls - two.controls).cwiseAbs().maxCoeff(), 1e-14 * (1 + one.controls.cwiseAbs().maxCoeff()));
  }
  PddpOptions bad;
  bad.threads = 0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("threads"), std::string::npos) << why;
}

}  // namespace
}  // namespace ocp
