// The least-squares form: Ceres, PDDP (shooting form of the same window) and Ipopt (its
// transcription) estimate θ and x_0 — on noiseless data to θ_true, on noisy data (fixed seed)
// to each other — and the COPS α-pinene fit reaches the published sum of squares.
#include "ocp/least_squares_form.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <cmath>
#include <random>

#include "ceres/ceres_estimator.h"
#include "ddp/pddp_solver.h"
#include "ipopt/ipopt_solver.h"
#include "ocp/autodiff.h"
#include "problems/alpha_pinene.h"
#include "problems/pendulum.h"
#include "sqp/sqp_solver.h"

namespace ocp {
namespace {

// A pendulum window: both states measured every step, known two-tone torque, θ = (m, l, b).
EstimationWindow PendulumWindow(double noise, unsigned seed) {
  const int H = 50;
  const double dt = 0.05;
  const Vector theta_true = (Vector(3) << 1.0, 1.0, 0.1).finished();
  const auto f = MakeDiscretizedDynamics(tasks::PendulumDynamics{}, Integrator::kRK4, dt);
  EstimationWindow w;
  w.name = "pendulum_window";
  w.dynamics.assign(H, f);
  w.controls.resize(1, H);
  Matrix X(2, H + 1);
  X.col(0) << 0.4, -0.2;
  for (int t = 0; t < H; ++t) {
    w.controls(0, t) = 2.0 * std::sin(0.3 * t) + std::cos(0.7 * t);
    f->Evaluate(X.col(t), w.controls.col(t), theta_true, X.col(t + 1));
  }
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  w.measurements = X + noise * Matrix::NullaryExpr(2, H + 1, [&] { return gauss(rng); });
  w.measurement_weight = Vector::Constant(2, 10.0);
  w.process_weight = Vector::Constant(2, 100.0);
  w.arrival_state = w.measurements.col(0);
  w.arrival_weight = Vector::Zero(2);
  w.theta_prior = Vector::Zero(3);
  w.theta_prior_weight = Vector::Zero(3);
  w.theta_bounds = Bounds::Box((Vector(3) << 0.1, 0.2, 0.0).finished(), (Vector(3) << 10.0, 5.0, 2.0).finished());
  w.theta_guess = (Vector(3) << 1.3, 0.8, 0.3).finished();
  w.x0_guess = w.measurements.col(0) + Vector::Constant(2, 0.05);
  return w;
}

struct Estimates {
  SolveReport ceres, pddp, ipopt;
};
Estimates SolveAllThree(const EstimationWindow& window) {
  const LeastSquaresForm form(window);
  const Problem shooting = form.ShootingProblem();
  IpoptOptions io;
  io.tolerance = 1e-12;
  PddpOptions po;
  po.gradient_tolerance = 1e-12;
  return {CeresEstimator(form).Solve(), PddpSolver(shooting, po).Solve(), IpoptSolver(shooting, io).Solve()};
}

TEST(LeastSquares, NoiselessWindowRecoversThetaAndFirstStateWithCeresPddpAndIpopt) {
  const Vector truth = (Vector(5) << 1.0, 1.0, 0.1, 0.4, -0.2).finished();  // (θ, x_0)
  const Estimates e = SolveAllThree(PendulumWindow(0.0, 1));
  for (const SolveReport* r : {&e.ceres, &e.pddp, &e.ipopt}) {
    ASSERT_EQ(r->status, SolveStatus::kConverged) << r->solver << ": " << r->reason;
    std::printf("%-6s theta' = (%.9f %.9f %.9f %.9f %.9f), cost %.3g, %d it\n", r->solver.c_str(), r->theta[0],
                r->theta[1], r->theta[2], r->theta[3], r->theta[4], r->cost, r->iterations);
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(r->theta[i], truth[i], 1e-6 * std::abs(truth[i])) << r->solver << " " << i;
  }
}

TEST(LeastSquares, NoisyWindowGivesTheSameEstimateInEveryForm) {
  const Estimates e = SolveAllThree(PendulumWindow(0.01, 7));
  for (const SolveReport* r : {&e.ceres, &e.pddp, &e.ipopt})
    ASSERT_EQ(r->status, SolveStatus::kConverged) << r->solver << ": " << r->reason;
  std::printf("noisy: Ceres m = %.9f, PDDP m = %.9f, Ipopt m = %.9f; costs %.12g %.12g %.12g\n", e.ceres.theta[0],
              e.pddp.theta[0], e.ipopt.theta[0], e.ceres.cost, e.pddp.cost, e.ipopt.cost);
  EXPECT_GT(std::abs(e.ceres.theta[0] - 1.0), 1e-6);  // the noise moves the estimate...
  for (int i = 0; i < 5; ++i) {                       // ...the same way in every form
    EXPECT_NEAR(e.pddp.theta[i], e.ceres.theta[i], 1e-5 * std::max(1e-2, std::abs(e.ceres.theta[i]))) << i;
    EXPECT_NEAR(e.ipopt.theta[i], e.ceres.theta[i], 1e-5 * std::max(1e-2, std::abs(e.ceres.theta[i]))) << i;
  }
  EXPECT_NEAR(e.pddp.cost, e.ceres.cost, 1e-8 * e.ceres.cost);
}

// Ceres' own numeric differentiation of the process residuals (for black-box models) reaches the
// estimate of the autodiff Jacobians on the noisy window.
TEST(LeastSquares, CeresNumericDiffJacobiansGiveTheSameEstimate) {
  const LeastSquaresForm form(PendulumWindow(0.01, 7));
  CeresEstimatorOptions numeric;
  numeric.jacobians = CeresEstimatorOptions::Jacobians::kNumericDiff;
  const SolveReport exact = CeresEstimator(form).Solve(), differenced = CeresEstimator(form, numeric).Solve();
  ASSERT_EQ(exact.status, SolveStatus::kConverged) << exact.reason;
  ASSERT_EQ(differenced.status, SolveStatus::kConverged) << differenced.reason;
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(differenced.theta[i], exact.theta[i], 1e-6 * std::max(1e-2, std::abs(exact.theta[i]))) << i;
  EXPECT_NEAR(differenced.cost, exact.cost, 1e-8 * exact.cost);
  numeric.formulation = CeresEstimatorOptions::Formulation::kSingleShooting;
  EXPECT_EQ(CeresEstimator(form, numeric).Solve().status, SolveStatus::kInvalidOptions);
}

TEST(LeastSquares, AlphaPineneReachesThePublishedSumOfSquares) {
  const tasks::AlphaPineneConstants c;
  const LeastSquaresForm form(tasks::MakeAlphaPineneWindow());
  CeresEstimatorOptions o;
  o.formulation = CeresEstimatorOptions::Formulation::kSingleShooting;
  const SolveReport ceres = CeresEstimator(form, o).Solve();
  ASSERT_EQ(ceres.status, SolveStatus::kConverged) << ceres.reason;
  const double ssq = 2.0 * ceres.cost;
  std::printf("alpha_pinene: Ceres SSQ = %.8f (published %.3f, reference fit %.8f)\n", ssq, c.published_sum_of_squares,
              c.reference_sum_of_squares);
  EXPECT_NEAR(ssq, c.published_sum_of_squares, 5e-4);
  EXPECT_NEAR(ssq, c.reference_sum_of_squares, 1e-5 * c.reference_sum_of_squares);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(ceres.theta[i], c.reference_theta[i], 1e-4 * c.reference_theta[i]) << i;
  // PDDP on the shooting form of the same window (the model exact up to W_w = 1e4).
  const SolveReport pddp = PddpSolver(form.ShootingProblem()).Solve();
  ASSERT_EQ(pddp.status, SolveStatus::kConverged) << pddp.reason;
  std::printf("alpha_pinene: PDDP SSQ = %.8f\n", 2.0 * pddp.cost);
  EXPECT_NEAR(2.0 * pddp.cost, ssq, 1e-6 * ssq);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(pddp.theta[i], ceres.theta[i], 1e-5 * c.reference_theta[i]) << i;
}

// Ceres' "convergence" on a step or cost change below tolerance is not a minimum by itself:
// stopped early on loose tolerances, the noisy window's fit is a numerical failure that says so
// (MINPACK's cosine test fails and the residual is not zero); with the defaults it converges.
TEST(LeastSquares, CeresStopsOnStepOrCostChangeAreCheckedForStationarity) {
  const LeastSquaresForm form(PendulumWindow(0.01, 7));
  for (const char* which : {"parameter", "function"}) {
    CeresEstimatorOptions loose;
    (std::string(which) == "parameter" ? loose.parameter_tolerance : loose.function_tolerance) = 0.9;
    const SolveReport stalled = CeresEstimator(form, loose).Solve();
    EXPECT_EQ(stalled.status, SolveStatus::kNumericalFailure) << which << ": " << stalled.reason;
    EXPECT_NE(stalled.reason.find("away from a minimum"), std::string::npos) << stalled.reason;
  }
  const SolveReport fit = CeresEstimator(form).Solve();
  EXPECT_EQ(fit.status, SolveStatus::kConverged) << fit.reason;
}

// First-order optimality of a single-shooting fit, checked without Ceres: the objective of
// the rolled-out states as a function of z = (θ, x_0), differentiated by central differences.
// A free component's derivative must vanish (relative to the cost); one on a bound must point
// out of the box. Returns the worst violation relative to max(1, cost).
double ShootingKktViolation(const LeastSquaresForm& form, const SolveReport& fit) {
  const int np = form.np(), nx = form.nx();
  const Vector z = fit.theta;  // (θ, x_0)
  auto phi = [&](const Vector& v) { return form.Objective(form.Rollout(v.tail(nx), v.head(np)), v.head(np)); };
  const Bounds& bounds = form.window().theta_bounds;
  const double cost = phi(z);
  double worst = 0.0;
  for (int j = 0; j < np + nx; ++j) {
    // The smallest of three step sizes: the rollout of an unstable model has large third
    // derivatives (truncation error 0.15 at h = 1e-5, 1e-7 at 1e-8), a non-stationary
    // point a derivative that persists at every step.
    double g = INFINITY;
    for (const double relative_step : {1e-6, 1e-7, 1e-8}) {
      const double h = relative_step * std::max(1.0, std::abs(z(j)));
      Vector plus = z, minus = z;
      plus(j) += h;
      minus(j) -= h;
      const double estimate = (phi(plus) - phi(minus)) / (2.0 * h);
      if (std::abs(estimate) < std::abs(g)) g = estimate;
    }
    const bool on_lower = j < np && bounds.size() && z(j) <= bounds.lower(j);
    const bool on_upper = j < np && bounds.size() && z(j) >= bounds.upper(j);
    if ((on_lower && g > 0.0) || (on_upper && g < 0.0)) continue;
    worst = std::max(worst, std::abs(g));
  }
  return worst / std::max(1.0, cost);
}

// A parameter held at its bound: the damping's lower bound 0.4 lies above the data's 0.1, so
// the fit's minimum has b on the bound with a non-zero gradient there. Ceres' projected steps
// stalled there (parameter tolerance at twice the optimal cost, reported as a numerical
// failure by the stationarity test); fixing the bound-held components and solving again
// converges, in the full-state form to Ipopt's transcription of the same window, in single
// shooting (another problem: no process noise) to a point that passes an independent check.
TEST(LeastSquares, CeresConvergesWithAParameterOnItsBound) {
  EstimationWindow w = PendulumWindow(0.01, 3);
  w.theta_bounds.lower(2) = 0.4;
  w.theta_guess(2) = 0.6;
  const LeastSquaresForm form(w);
  IpoptOptions io;
  io.tolerance = 1e-12;
  const SolveReport ipopt = IpoptSolver(form.ShootingProblem(), io).Solve();
  ASSERT_EQ(ipopt.status, SolveStatus::kConverged) << ipopt.reason;
  const SolveReport full_state = CeresEstimator(form).Solve();
  ASSERT_EQ(full_state.status, SolveStatus::kConverged) << full_state.reason;
  EXPECT_DOUBLE_EQ(full_state.theta(2), 0.4);
  EXPECT_NEAR(full_state.cost, ipopt.cost, 1e-7 * ipopt.cost);
  EXPECT_NEAR(full_state.theta(0), ipopt.theta(0), 1e-5);
  EXPECT_NEAR(full_state.theta(1), ipopt.theta(1), 1e-5);

  CeresEstimatorOptions co;
  co.formulation = CeresEstimatorOptions::Formulation::kSingleShooting;
  const SolveReport shooting = CeresEstimator(form, co).Solve();
  ASSERT_EQ(shooting.status, SolveStatus::kConverged) << shooting.reason;
  EXPECT_DOUBLE_EQ(shooting.theta(2), 0.4);
  EXPECT_LT(ShootingKktViolation(form, shooting), 1e-6) << shooting.reason;
}

// An unstable model in single shooting: the pendulum released near upright over a 2.5 s window
// (e-folding time about 0.32 s), from a far θ guess, so the rollout's residuals grow like
// e^{λt}. Whatever Ceres reports for several stopping tolerances, it is `converged` only where
// the independent first-order check holds.
TEST(LeastSquares, CeresSingleShootingOnAnUnstableModelConvergesOnlyAtAMinimum) {
  EstimationWindow w = PendulumWindow(0.01, 5);
  const int H = static_cast<int>(w.controls.cols());
  const Vector theta_true = (Vector(3) << 1.0, 1.0, 0.1).finished();
  Matrix X(2, H + 1);
  X.col(0) << 3.1, 0.0;
  w.controls.setZero();
  for (int t = 0; t < H; ++t) w.dynamics[t]->Evaluate(X.col(t), w.controls.col(t), theta_true, X.col(t + 1));
  std::mt19937 rng(5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  w.measurements = X + 0.01 * Matrix::NullaryExpr(2, H + 1, [&] { return gauss(rng); });
  w.arrival_state = w.measurements.col(0);
  w.theta_guess << 3.0, 0.4, 1.0;
  w.x0_guess = w.measurements.col(0) + Vector::Constant(2, 0.05);
  const LeastSquaresForm form(w);
  int converged = 0;
  for (const double tolerance : {1e-14, 1e-8, 1e-4, 1e-2}) {
    CeresEstimatorOptions co;
    co.formulation = CeresEstimatorOptions::Formulation::kSingleShooting;
    co.parameter_tolerance = co.function_tolerance = tolerance;
    const SolveReport fit = CeresEstimator(form, co).Solve();
    if (fit.status != SolveStatus::kConverged) continue;
    ++converged;
    // 1e-4: the status' test is MINPACK's scale-free cosine (1e-6); x_0's columns are ~1e3
    // times θ's here, so a cosine of 1e-6 allows a plain derivative of some 1e-5 of the cost.
    EXPECT_LT(ShootingKktViolation(form, fit), 1e-4) << tolerance << ": " << fit.reason;
  }
  EXPECT_GE(converged, 1);  // with the default tolerances at least
  std::printf("unstable single shooting: converged for %d of 4 stopping tolerances\n", converged);
}

TEST(LeastSquares, ThetaInformationIsTheCurvatureOfTheProfileCost) {
  // At a zero-residual fit the Gauss-Newton Hessian is the exact one, so the information
  // ThetaInformation returns must be the Hessian of the profile cost J*(θ) = min_X J(X, θ),
  // here by central differences of Ceres fits with θ held by a stiff prior (weight 1e5: it
  // moves J* by ½‖g‖²/1e10, far below what the differences resolve).
  const EstimationWindow window = PendulumWindow(0.0, 1);
  const Vector theta = (Vector(3) << 1.0, 1.0, 0.1).finished();
  const LeastSquaresForm form(window);
  const SolveReport fit = CeresEstimator(form).Solve();
  ASSERT_EQ(fit.status, SolveStatus::kConverged) << fit.reason;
  const Matrix information = form.ThetaInformation(fit.states, theta);
  auto profile = [&](const Vector& th) {
    EstimationWindow held = window;
    held.theta_prior = th;
    held.theta_prior_weight = Vector::Constant(3, 1e5);
    held.theta_guess = th;
    const SolveReport r = CeresEstimator(LeastSquaresForm(held)).Solve(fit.states, th);
    EXPECT_TRUE(r.usable()) << r.reason;
    return LeastSquaresForm(window).Objective(r.states, r.theta.head(3));
  };
  const double h = 1e-3;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      auto at = [&](double si, double sj) {
        Vector th = theta;
        th[i] += si * h;
        th[j] += sj * h;
        return profile(th);
      };
      const double fd = (at(1, 1) - at(1, -1) - at(-1, 1) + at(-1, -1)) / (4 * h * h);
      EXPECT_NEAR(information(i, j), fd, 1e-3 * information.diagonal().maxCoeff()) << i << ", " << j;
    }
  EXPECT_GT(information.ldlt().vectorD().minCoeff(), 0.0) << "θ is identifiable from this window";
}

// x⁺ = x + p·u with a Jacobian that is NaN where x[0] > 1 (a physics engine's unstable step).
class NanJacobianAboveOne final : public DynamicsModel {
 public:
  NanJacobianAboveOne() : DynamicsModel(1, 1, 1) {}
  void Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, VectorRef out) const override {
    out[0] = x[0] + p[0] * u[0];
  }
  void Jacobian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, VectorRef out,
                MatrixRef J) const override {
    Evaluate(x, u, p, out);
    J << 1.0, p[0], u[0];
    if (x[0] > 1.0) J.setConstant(NAN);
  }
  void WeightedHessian(const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef&,
                       MatrixRef H) const override {
    H.setZero();
  }
  DerivativeSource derivative_source() const override { return DerivativeSource::kAnalytic; }
};

TEST(LeastSquares, ThetaInformationOfAnUnmeasuredOrBrokenWindow) {
  EstimationWindow w;
  w.dynamics.assign(3, std::make_shared<const NanJacobianAboveOne>());
  w.controls = Matrix::Constant(1, 3, 1.0);
  w.measurements = Matrix::Zero(1, 4);
  w.measured = {true, false, false, true};  // x_1, x_2 unmeasured: seen only through the dynamics
  w.measurement_weight = Vector::Constant(1, 1.0);
  w.process_weight = Vector::Constant(1, 1.0);
  w.arrival_state = Vector::Zero(1);
  w.arrival_weight = Vector::Zero(1);
  w.theta_prior = Vector::Zero(1);
  w.theta_prior_weight = Vector::Zero(1);
  w.theta_guess = Vector::Constant(1, 0.1);
  const LeastSquaresForm form(w);
  Matrix X(1, 4);
  X << 0.0, 0.1, 0.2, 0.3;
  const Matrix information = form.ThetaInformation(X, Vector::Constant(1, 0.1));
  // Linear in (x, θ): the Schur complement of the 5 × 5 normal matrix, formed here by hand
  // (x_1 and x_2 are seen only through the process residuals).
  Matrix J = Matrix::Zero(5, 5);  // rows: y_0, y_3, w_0, w_1, w_2; columns x_0..x_3, θ
  J(0, 0) = 1.0;
  J(1, 3) = 1.0;
  for (int t = 0; t < 3; ++t) {
    J(2 + t, t) = -1.0;
    J(2 + t, t + 1) = 1.0;
    J(2 + t, 4) = -1.0;
  }
  const Matrix N = J.transpose() * J;
  const Vector border = N.block(0, 4, 4, 1);
  const double expected = N(4, 4) - border.dot(N.topLeftCorner(4, 4).ldlt().solve(border));
  EXPECT_NEAR(information(0, 0), expected, 1e-12);
  X(0, 2) = 2.0;  // where the model's Jacobian is NaN: named, not propagated
  try {
    form.ThetaInformation(X, Vector::Constant(1, 0.1));
    ADD_FAILURE() << "expected InvalidProblemError";
  } catch (const InvalidProblemError& e) {
    EXPECT_EQ(e.field(), "dynamics[2]");
  }
}

TEST(LeastSquares, ARootPriorWithDiagonalRootIsTheDiagonalPrior) {
  // theta_prior_root = diag(W_θ) must be the same prior as theta_prior_weight = W_θ, for Ceres
  // and for the shooting form (PDDP): the same estimates and costs.
  EstimationWindow diagonal = PendulumWindow(0.01, 7);
  diagonal.theta_prior = (Vector(3) << 1.2, 0.9, 0.2).finished();
  diagonal.theta_prior_weight = (Vector(3) << 3.0, 1.0, 5.0).finished();
  EstimationWindow root = diagonal;
  root.theta_prior_weight.setZero();
  root.theta_prior_root = diagonal.theta_prior_weight.asDiagonal();
  PddpOptions po;
  po.gradient_tolerance = 1e-12;
  const SolveReport cd = CeresEstimator(LeastSquaresForm(diagonal)).Solve(), cr = CeresEstimator(LeastSquaresForm(root)).Solve();
  const SolveReport pd = PddpSolver(LeastSquaresForm(diagonal).ShootingProblem(), po).Solve();
  const SolveReport pr = PddpSolver(LeastSquaresForm(root).ShootingProblem(), po).Solve();
  for (const SolveReport* r : {&cd, &cr, &pd, &pr}) ASSERT_EQ(r->status, SolveStatus::kConverged) << r->reason;
  EXPECT_GT((cd.theta.head(3) - PendulumWindow(0.01, 7).theta_guess).norm(), 1e-3);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(cr.theta[i], cd.theta[i], 1e-8) << i;
    EXPECT_NEAR(pr.theta[i], pd.theta[i], 1e-8) << i;
    EXPECT_NEAR(pd.theta[i], cd.theta[i], 1e-5) << i;
  }
  EXPECT_NEAR(cr.cost, cd.cost, 1e-10 * cd.cost);
  EXPECT_NEAR(LeastSquaresForm(root).Objective(cd.states, cd.theta.head(3)), cd.cost, 1e-10 * cd.cost);
}

// A window whose x_0 is partly known (the angle, set by the experiment): every form holds that
// component at its value and they reach the same estimate, which differs from the one with x_0
// wholly unknown. θ's information then is that of a window whose arrival cost pins the known
// component (a weight of 1e6: the limit, to its precision).
TEST(LeastSquares, KnownInitialStatesAreHeldByEveryForm) {
  EstimationWindow w = PendulumWindow(0.01, 7);
  const SolveReport free = CeresEstimator(LeastSquaresForm(w)).Solve();
  w.x0_guess = (Vector(2) << 0.4, -0.1).finished();  // the angle known; the rate a guess
  w.known_initial_states = {0};
  const LeastSquaresForm form(w);
  EXPECT_EQ(form.StartStates()(0, 0), 0.4);
  w.start_from_measurements = true;
  EXPECT_EQ(LeastSquaresForm(w).StartStates()(0, 0), 0.4);
  w.start_from_measurements = false;
  CeresEstimatorOptions shooting_options;
  shooting_options.formulation = CeresEstimatorOptions::Formulation::kSingleShooting;
  PddpOptions po;
  po.gradient_tolerance = 1e-12;
  IpoptOptions io;
  io.tolerance = 1e-12;
  SqpOptions so;
  so.tolerance = 1e-10;
  const Problem shooting = form.ShootingProblem();
  const SolveReport ceres = CeresEstimator(form).Solve(), ceres_shooting = CeresEstimator(form, shooting_options).Solve(),
                    pddp = PddpSolver(shooting, po).Solve(), ipopt = IpoptSolver(shooting, io).Solve(),
                    sqp = SqpSolver(shooting, so).Solve();
  ASSERT_EQ(free.status, SolveStatus::kConverged) << free.reason;
  for (const SolveReport* r : {&ceres, &pddp, &ipopt, &sqp}) {
    ASSERT_EQ(r->status, SolveStatus::kConverged) << r->solver << ": " << r->reason;
    EXPECT_EQ(r->theta[3], 0.4) << r->solver;  // θ' = (m, l, b, x_0)
    EXPECT_NEAR(r->cost, ceres.cost, 1e-8 * ceres.cost) << r->solver;
    for (int i = 0; i < 5; ++i)
      EXPECT_NEAR(r->theta[i], ceres.theta[i], 1e-5 * std::max(1e-2, std::abs(ceres.theta[i]))) << r->solver << " " << i;
  }
  // Single shooting is the exact-model limit of the same window: the same x_0 rule, another cost.
  ASSERT_EQ(ceres_shooting.status, SolveStatus::kConverged) << ceres_shooting.reason;
  EXPECT_EQ(ceres_shooting.theta[3], 0.4);
  EXPECT_NE(free.theta[3], 0.4);  // the free estimate of the angle fits the noise...
  EXPECT_GT(ceres.cost, free.cost);  // ...which holding it at the truth costs
  EstimationWindow pinned = w;
  pinned.known_initial_states.clear();
  pinned.arrival_state = w.x0_guess;
  pinned.arrival_weight << 1e6, 0.0;
  const Vector theta = ceres.theta.head(3);
  const Matrix known = LeastSquaresForm(w).ThetaInformation(ceres.states, theta);
  const Matrix limit = LeastSquaresForm(pinned).ThetaInformation(ceres.states, theta);
  EXPECT_LT((known - limit).norm(), 1e-5 * limit.norm());
  const Matrix unknown_x0 = LeastSquaresForm(PendulumWindow(0.01, 7)).ThetaInformation(ceres.states, theta);
  EXPECT_GT((known - unknown_x0).norm(), 1e-3 * known.norm());  // knowing x_0 adds information
  // All of x_0 known: Ceres holds the whole block (both forms) and PDDP its whole θ' tail.
  w.known_initial_states = {1, 0};
  const LeastSquaresForm all(w);
  for (const SolveReport& r : {CeresEstimator(all).Solve(), CeresEstimator(all, shooting_options).Solve(),
                               PddpSolver(all.ShootingProblem(), po).Solve()}) {
    ASSERT_EQ(r.status, SolveStatus::kConverged) << r.solver << ": " << r.reason;
    EXPECT_EQ(r.theta[3], 0.4) << r.solver;
    EXPECT_EQ(r.theta[4], -0.1) << r.solver;
  }
}

TEST(LeastSquares, BadWindowsNameTheField) {
  auto field_of = [](const EstimationWindow& w) {
    try {
      LeastSquaresForm form(w);
    } catch (const InvalidProblemError& e) {
      return e.field();
    }
    return std::string();
  };
  EstimationWindow w = PendulumWindow(0.0, 1);
  w.measurements = Matrix::Zero(3, w.measurements.cols());
  EXPECT_EQ(field_of(w), "measurements");
  w = PendulumWindow(0.0, 1);
  w.measurements(1, 12) = NAN;
  EXPECT_EQ(field_of(w), "measurements[1][12]");
  w = PendulumWindow(0.0, 1);
  w.controls.conservativeResize(1, 10);
  EXPECT_EQ(field_of(w), "controls");
  w = PendulumWindow(0.0, 1);
  w.measured_states = {0, 5};
  EXPECT_EQ(field_of(w), "measured_states");
  w = PendulumWindow(0.0, 1);
  w.process_weight.setZero();
  EXPECT_EQ(field_of(w), "process_weight");
  w = PendulumWindow(0.0, 1);
  w.known_initial_states = {2};
  EXPECT_EQ(field_of(w), "known_initial_states");
  w.known_initial_states = {1, 1};
  EXPECT_EQ(field_of(w), "known_initial_states");
  w.known_initial_states = {1};
  w.x0_guess = Vector();
  EXPECT_EQ(field_of(w), "x0_guess");
  // θ bounds are checked as the Problem's: one side alone (the Ceres clamp read the empty side
  // and crashed), lower > upper, NaN, a side no value satisfies.
  const int np = static_cast<int>(w.theta_guess.size());
  w = PendulumWindow(0.0, 1);
  w.theta_bounds.lower = Vector::Zero(np);
  w.theta_bounds.upper = Vector();
  EXPECT_EQ(field_of(w), "theta_bounds.upper");
  w.theta_bounds.upper = Vector::Constant(np, -1.0);
  EXPECT_EQ(field_of(w), "theta_bounds[0]");
  w.theta_bounds.upper = Vector::Constant(np, NAN);
  EXPECT_EQ(field_of(w), "theta_bounds.upper[0]");
  w.theta_bounds.lower = Vector::Constant(np, INFINITY);
  w.theta_bounds.upper = Vector::Constant(np, INFINITY);
  EXPECT_EQ(field_of(w), "theta_bounds.lower[0]");
  CeresEstimatorOptions bad;
  bad.linear_solver = "magic";
  EXPECT_EQ(CeresEstimator(LeastSquaresForm(PendulumWindow(0.0, 1)), bad).Solve().status, SolveStatus::kInvalidOptions);
}

}  // namespace
}  // namespace ocp
