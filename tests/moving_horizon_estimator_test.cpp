// The moving-horizon estimator (mpc/moving_horizon_estimator.h) on the cart-pole under a known,
// exciting force: each warm-started window starts at a lower cost than the measurements and
// reaches the minimum a cold solve of the same window finds (an independent Ceres solve);
// on exact data θ and the state are found; the state's arrival cost is the previous window's
// estimate; lost measurements are left out; bad options name their field.
#include "mpc/moving_horizon_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mpc/cartpole_scenario.h"

namespace ocp {
namespace {

struct Data {
  std::shared_ptr<const DynamicsModel> model;
  Vector theta_true, theta_initial;
  Matrix X, Y, U;  // nx × (steps + 1), nx × (steps + 1), nu × steps
};

// The cart-pole of the adaptive-MPC scenario driven by u_t = 4 sin(0.2 t) + 2 cos(0.53 t).
Data Simulate(int steps, double noise, unsigned seed = 3) {
  const AdaptiveMpcScenario s = MakeCartpoleAdaptiveScenario();
  Data d{s.model, s.theta_true, s.theta_initial, Matrix(4, steps + 1), Matrix(4, steps + 1), Matrix(1, steps)};
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise > 0.0 ? noise : 1.0);
  d.X.col(0) << 0.0, 0.3, 0.0, 0.0;
  for (int t = 0; t <= steps; ++t) {
    if (t > 0) d.model->Evaluate(d.X.col(t - 1), d.U.col(t - 1), d.theta_true, d.X.col(t));
    for (int i = 0; i < 4; ++i) d.Y(i, t) = d.X(i, t) + (noise > 0.0 ? gauss(rng) : 0.0);
    if (t < steps) d.U(0, t) = 4.0 * std::sin(0.2 * t) + 2.0 * std::cos(0.53 * t);
  }
  return d;
}

MovingHorizonEstimatorOptions Options(int window) {
  MovingHorizonEstimatorOptions o;
  o.window = window;
  o.min_window = 5;
  o.measurement_weight = Vector::Constant(4, 100.0);
  o.process_weight = Vector::Constant(4, 1000.0);
  o.theta_prior_weight = Vector::Constant(3, 0.1);
  o.theta_bounds = Bounds::Box(Vector::Constant(3, 0.01), Vector::Constant(3, 10.0));
  return o;
}

TEST(MovingHorizonEstimator, WarmStartBeginsLowerAndReachesTheColdMinimum) {
  const Data d = Simulate(60, 0.01);
  MovingHorizonEstimatorOptions warm_options = Options(15), cold_options = Options(15);
  warm_options.state_arrival_weight = Vector::Constant(4, 30.0);
  cold_options.state_arrival_weight = warm_options.state_arrival_weight;
  cold_options.warm_start = false;
  MovingHorizonEstimator warm(d.model, d.theta_initial, d.Y.col(0), warm_options);
  MovingHorizonEstimator cold(d.model, d.theta_initial, d.Y.col(0), cold_options);
  int warm_iterations = 0, cold_iterations = 0, windows = 0, warm_lower = 0;
  for (int k = 0; k < 60; ++k) {
    warm.Push(d.U.col(k), d.Y.col(k + 1));
    cold.Push(d.U.col(k), d.Y.col(k + 1));
    const MheWindowReport& w = warm.Estimate();
    const MheWindowReport& c = cold.Estimate();
    if (w.horizon == 0) continue;
    ASSERT_EQ(w.status, SolveStatus::kConverged) << "step " << k + 1 << ": " << w.reason;
    ASSERT_EQ(c.status, SolveStatus::kConverged) << "step " << k + 1 << ": " << c.reason;
    EXPECT_EQ(w.warm_started, windows > 0);
    EXPECT_FALSE(c.warm_started);
    // The same window solved afresh, from its measurements.
    EstimationWindow fresh = warm.last_window();
    fresh.start_from_measurements = true;
    const SolveReport independent = CeresEstimator(LeastSquaresForm(fresh)).Solve();
    ASSERT_EQ(independent.status, SolveStatus::kConverged);
    EXPECT_NEAR(w.cost, independent.cost, 1e-8 * independent.cost) << "step " << k + 1;
    EXPECT_LT((warm.theta() - independent.theta.head(3)).lpNorm<Eigen::Infinity>(), 1e-6) << "step " << k + 1;
    warm_iterations += w.iterations;
    cold_iterations += c.iterations;
    if (windows > 0) warm_lower += w.initial_cost < c.initial_cost;
    ++windows;
  }
  // Iteration counts are reported, not asserted: with Ceres' tight tolerances they are set by
  // the end game, and differ by a few either way from window to window.
  std::printf("windows %d: Ceres iterations warm %d, cold %d; warm start lower in %d\n", windows, warm_iterations,
              cold_iterations, warm_lower);
  EXPECT_EQ(windows, 56);
  EXPECT_EQ(warm_lower, windows - 1);  // the measurements' defects cost more than a shifted solution
  // Warm and cold see the same priors only up to their own earlier estimates: close, not equal.
  EXPECT_LT((warm.theta() - cold.theta()).lpNorm<Eigen::Infinity>(), 1e-3);
}

TEST(MovingHorizonEstimator, ExactDataGiveTheTrueThetaAndState) {
  const Data d = Simulate(40, 0.0);
  MovingHorizonEstimator mhe(d.model, d.theta_initial, d.Y.col(0), Options(20));
  for (int k = 0; k < 40; ++k) {
    mhe.Push(d.U.col(k), d.Y.col(k + 1));
    const MheWindowReport& r = mhe.Estimate();
    if (r.horizon > 0) {
      ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
    }
  }
  EXPECT_EQ(mhe.last_report().horizon, 20);
  EXPECT_LT((mhe.theta() - d.theta_true).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_LT((mhe.state() - d.X.col(40)).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_GT(mhe.theta_arrival().information().norm(), 0.0);  // full windows carried θ's information
}

TEST(MovingHorizonEstimator, StateArrivalCostIsThePreviousWindowsEstimate) {
  const Data d = Simulate(30, 0.01);
  MovingHorizonEstimatorOptions o = Options(10);
  o.state_arrival_weight = Vector::Constant(4, 30.0);
  MovingHorizonEstimator mhe(d.model, d.theta_initial, d.Y.col(0), o);
  Matrix previous;
  for (int k = 0; k < 30; ++k) {
    mhe.Push(d.U.col(k), d.Y.col(k + 1));
    const MheWindowReport& r = mhe.Estimate();
    if (r.horizon == 0) continue;
    ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
    const EstimationWindow& w = mhe.last_window();
    if (r.horizon < 10 || previous.cols() < 11) {  // growing: no arrival cost on the state
      EXPECT_TRUE(w.arrival_weight.isZero(0.0)) << "step " << k + 1;
    } else {  // sliding by one stage: x̄ = the previous window's estimate of this one's first state
      EXPECT_EQ(w.arrival_weight, o.state_arrival_weight);
      EXPECT_EQ(w.arrival_state, Vector(previous.col(1))) << "step " << k + 1;
    }
    previous = mhe.last_states();
  }
}

TEST(MovingHorizonEstimator, LostMeasurementsAreLeftOut) {
  Data d = Simulate(30, 0.01);
  for (int t : {12, 13, 20}) d.Y.col(t).setConstant(NAN);
  MovingHorizonEstimator mhe(d.model, d.theta_initial, d.Y.col(0), Options(10));
  for (int k = 0; k < 30; ++k) {
    mhe.Push(d.U.col(k), d.Y.col(k + 1));
    if (k + 1 == 13) {
      EXPECT_TRUE(mhe.state().allFinite());  // y_13 lost: x̂_13 is the model's prediction
    }
    const MheWindowReport& r = mhe.Estimate();
    if (r.horizon == 0) continue;
    ASSERT_EQ(r.status, SolveStatus::kConverged) << "step " << k + 1 << ": " << r.reason;
    const EstimationWindow& w = mhe.last_window();
    for (int j = 0; j <= r.horizon; ++j) {
      const int t = k + 1 - r.horizon + j;
      EXPECT_EQ(w.measured[j], t != 12 && t != 13 && t != 20) << "step " << k + 1 << ", stage " << t;
    }
    ASSERT_TRUE(mhe.state().allFinite());
  }
  EXPECT_LT((mhe.state() - d.X.col(30)).lpNorm<Eigen::Infinity>(), 0.05);
}

TEST(MovingHorizonEstimator, BadOptionsAreNamed) {
  const Data d = Simulate(2, 0.0);
  auto field_of = [&](auto change, const Vector& theta, const Vector& y0) {
    MovingHorizonEstimatorOptions o = Options(10);
    change(o);
    try {
      const MovingHorizonEstimator unused(d.model, theta, y0, o);
    } catch (const InvalidProblemError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  const Vector th = d.theta_initial, y0 = d.Y.col(0);
  auto none = [](MovingHorizonEstimatorOptions&) {};
  EXPECT_EQ(field_of([](MovingHorizonEstimatorOptions& o) { o.window = 0; }, th, y0), "window");
  EXPECT_EQ(field_of([](MovingHorizonEstimatorOptions& o) { o.min_window = 11; }, th, y0), "min_window");
  EXPECT_EQ(field_of([](MovingHorizonEstimatorOptions& o) { o.measurement_weight = Vector::Ones(3); }, th, y0),
            "measurement_weight");
  EXPECT_EQ(field_of([](MovingHorizonEstimatorOptions& o) { o.process_weight[1] = -1.0; }, th, y0),
            "process_weight");
  EXPECT_EQ(field_of([](MovingHorizonEstimatorOptions& o) { o.state_arrival_weight = Vector::Ones(2); }, th, y0),
            "state_arrival_weight");
  EXPECT_EQ(field_of([](MovingHorizonEstimatorOptions& o) { o.theta_arrival.forgetting = 0.0; }, th, y0),
            "theta_arrival");
  EXPECT_EQ(field_of(none, Vector::Ones(2), y0), "theta_initial");
  EXPECT_EQ(field_of(none, th, Vector::Constant(4, NAN)), "y0");
  MovingHorizonEstimator mhe(d.model, th, y0, Options(10));
  try {
    mhe.Push(Vector::Ones(2), y0);
    ADD_FAILURE() << "a control of the wrong size was taken";
  } catch (const InvalidProblemError& e) {
    EXPECT_EQ(e.field(), "u");
  }
}

}  // namespace
}  // namespace ocp
