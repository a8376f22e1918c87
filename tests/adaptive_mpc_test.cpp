// Closed-loop adaptive MPC on the cartpole scenario (fixed seed): DDP-MPC on the wrong model
// fails; PDDP joint estimation-and-planning and the oracle succeed; the estimators recover θ_true,
// hold it under measurement noise (arrival cost) and follow a payload drop; one PDDP iteration per
// step suffices; the quadrotor's payload is found; the joint PDDP may plan from the measured
// state; an open-loop plan on the wrong model fails where the oracle's succeeds. Lost measurements keep the loop running; bad
// scenarios name the field. Asserts on success flags and parameter errors, never on time.
#include "mpc/adaptive_mpc.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "mpc/cartpole_scenario.h"
#include "mpc/quadrotor_scenario.h"

namespace ocp {
namespace {

TEST(AdaptiveMpc, WrongModelFailsJointPddpAndOracleSucceed) {
  const AdaptiveMpcScenario s = MakeCartpoleAdaptiveScenario();
  const ClosedLoopResult wrong = RunClosedLoop(s, AdaptiveController::kFixedWrong);
  const ClosedLoopResult joint = RunClosedLoop(s, AdaptiveController::kJoint);
  const ClosedLoopResult oracle = RunClosedLoop(s, AdaptiveController::kOracle);
  const ClosedLoopResult two_stage = RunClosedLoop(s, AdaptiveController::kTwoStage);
  for (const ClosedLoopResult* r : {&wrong, &two_stage, &joint, &oracle})
    std::printf("%-16s success %d cost %.3f final theta error %.3g\n", r->controller.c_str(), r->success, r->cost,
                r->final_theta_error);
  EXPECT_FALSE(wrong.success);
  EXPECT_TRUE(joint.success);
  EXPECT_TRUE(oracle.success);
  EXPECT_TRUE(two_stage.success);
  EXPECT_LT(joint.final_theta_error, 1e-3);
  EXPECT_LT(two_stage.final_theta_error, 1e-3);
  EXPECT_GT(wrong.cost, 10.0 * oracle.cost);
  EXPECT_EQ(joint.trace.size(), static_cast<size_t>(s.steps + 1));
}

TEST(AdaptiveMpc, LostMeasurementsKeepTheLoopRunning) {
  AdaptiveMpcScenario s = MakeCartpoleAdaptiveScenario();
  s.measurement_dropouts = {30, 31, 32, 60};
  for (auto controller : {AdaptiveController::kTwoStage, AdaptiveController::kJoint}) {
    const ClosedLoopResult r = RunClosedLoop(s, controller);
    EXPECT_TRUE(r.success) << r.controller;
    EXPECT_LT(r.final_theta_error, 1e-3) << r.controller;
    for (const ClosedLoopStep& step : r.trace) EXPECT_TRUE(step.u.allFinite()) << r.controller << " step " << step.step;
  }
}

// The joint PDDP planning from the measured state (a reset stage after its window; where a
// measurement is lost, from the window's prediction as before): on the cart-pole, whose window
// reproduces the measurements, it swings up and finds θ as the seed's formulation does.
TEST(AdaptiveMpc, JointPddpPlansFromTheMeasuredState) {
  AdaptiveMpcScenario s = MakeCartpoleAdaptiveScenario();
  s.joint_plan_from_measurement = true;
  s.measurement_dropouts = {30, 31, 60};
  const ClosedLoopResult r = RunClosedLoop(s, AdaptiveController::kJoint);
  std::printf("joint PDDP from the measurement: success %d, cost %.4f, final theta error %.3g\n", r.success, r.cost,
              r.final_theta_error);
  EXPECT_TRUE(r.success);
  EXPECT_LT(r.final_theta_error, 1e-3);
  EXPECT_EQ(r.estimator_failures, 0);
  EXPECT_EQ(r.trace.size(), static_cast<size_t>(s.steps + 1));
}

// The seed's "executing plan on true model": a plan made once on the wrong model and run without
// feedback fails the cart-pole's swing-up; the same on θ_true succeeds, the plant then following
// the plan exactly (no noise in this scenario). Adaptive controllers have no open-loop form.
TEST(AdaptiveMpc, AnOpenLoopPlanOnTheWrongModelFailsOnTheTrueOne) {
  const AdaptiveMpcScenario s = MakeCartpoleAdaptiveScenario();
  const ClosedLoopResult wrong = RunOpenLoop(s, AdaptiveController::kFixedWrong, 500);
  const ClosedLoopResult oracle = RunOpenLoop(s, AdaptiveController::kOracle, 500);
  std::printf("open loop: wrong model success %d cost %.3f (%s), oracle success %d cost %.4f (%s)\n", wrong.success,
              wrong.cost, wrong.trace.front().status.c_str(), oracle.success, oracle.cost,
              oracle.trace.front().status.c_str());
  EXPECT_FALSE(wrong.success);
  EXPECT_TRUE(oracle.success);
  EXPECT_GT(wrong.cost, 10.0 * oracle.cost);
  EXPECT_EQ(oracle.trace.front().status, "converged");
  EXPECT_DOUBLE_EQ(oracle.final_theta_error, 0.0);
  EXPECT_NEAR(wrong.final_theta_error, 0.3, 1e-12);  // pole mass 0.1 against 0.4, half-length 0.5 against 0.8
  EXPECT_EQ(oracle.trace.size(), static_cast<size_t>(s.steps + 1));
  auto field_of = [&](AdaptiveController controller, int iterations) {
    try {
      RunOpenLoop(s, controller, iterations);
    } catch (const InvalidProblemError& e) {
      return e.field();
    }
    return std::string("(none)");
  };
  EXPECT_EQ(field_of(AdaptiveController::kJoint, 500), "controller");
  EXPECT_EQ(field_of(AdaptiveController::kTwoStage, 500), "controller");
  EXPECT_EQ(field_of(AdaptiveController::kOracle, 0), "iterations");
}

// The largest relative θ error over steps [from, steps], against the plant's θ at each step.
double WorstThetaError(const AdaptiveMpcScenario& s, const ClosedLoopResult& r, int from) {
  double worst = 0.0;
  for (const ClosedLoopStep& step : r.trace) {
    if (step.step < from) continue;
    const Vector& truth = s.change_step >= 0 && step.step >= s.change_step ? s.theta_after : s.theta_true;
    worst = std::max(worst, ((step.theta_estimate - truth).cwiseAbs().array() / truth.array()).maxCoeff());
  }
  return worst;
}

TEST(AdaptiveMpc, ArrivalInformationHoldsTheEstimateWhenThePoleIsBalanced) {
  // Measurement noise σ = 0.01: once the pole is balanced the window carries no excitation, and
  // an estimator that only pulls towards its last estimate fits the noise (measured without the
  // arrival cost: the MHE's pole mass ran to its bound and the pole was lost, cost 956; the joint
  // PDDP kept the pole but ended with m_p = 1.53 for 0.4). Carrying the information of the data
  // that left the window holds θ within 5 % over the second half, for both estimators.
  CartpoleScenarioOptions o;
  o.measurement_noise = 0.01;
  AdaptiveMpcScenario s = MakeCartpoleAdaptiveScenario(o);
  for (auto controller : {AdaptiveController::kTwoStage, AdaptiveController::kJoint}) {
    s.carry_theta_information = true;
    const ClosedLoopResult r = RunClosedLoop(s, controller);
    std::printf("noisy %s: success %d cost %.3f worst theta error (second half) %.3g\n", r.controller.c_str(),
                r.success, r.cost, WorstThetaError(s, r, s.steps / 2));
    EXPECT_TRUE(r.success) << r.controller;
    EXPECT_LT(WorstThetaError(s, r, s.steps / 2), 0.05) << r.controller;
    EXPECT_DOUBLE_EQ(r.theta_error_second_half, WorstThetaError(s, r, s.steps / 2)) << r.controller;
    EXPECT_LE(r.solve_ms_median, r.solve_ms_p95) << r.controller;
    EXPECT_LE(r.solve_ms_p95, r.solve_ms_max) << r.controller;
    EXPECT_GT(r.estimation_ms_median, 0.0) << r.controller;
    EXPECT_GT(r.planning_ms_median, 0.0) << r.controller;
    EXPECT_EQ(r.estimator_iterations_median > 0.0, controller == AdaptiveController::kTwoStage) << r.controller;
    s.carry_theta_information = false;
    const ClosedLoopResult without = RunClosedLoop(s, controller);
    EXPECT_GT(WorstThetaError(s, without, s.steps / 2), 0.5) << r.controller << ": the case this test is about";
  }
}

TEST(AdaptiveMpc, ArrivalInformationLetsGoWhenThePayloadDrops) {
  // The pole's payload falls off half-way (m_p 0.4 -> 0.1): the first window whose fit is far
  // worse than the earlier ones drops the carried information, so the estimate follows the
  // plant instead of the old data.
  CartpoleScenarioOptions o;
  o.payload_drop = true;
  const AdaptiveMpcScenario s = MakeCartpoleAdaptiveScenario(o);
  for (auto controller : {AdaptiveController::kTwoStage, AdaptiveController::kJoint}) {
    const ClosedLoopResult r = RunClosedLoop(s, controller);
    EXPECT_TRUE(r.success) << r.controller;
    EXPECT_LT(r.final_theta_error, 1e-3) << r.controller;
    EXPECT_LT(WorstThetaError(s, r, s.change_step + s.estimation_window + 5), 1e-3) << r.controller;
  }
}

TEST(AdaptiveMpc, AnUnknownWindForceIsEstimatedAndCompensated) {
  // A constant 2 N force on the cart that the model does not know (θ's fourth component, believed
  // 0; the payload is known here): DDP on the belief balances the pole off the origin and fails
  // the |a| < 0.1 m test, both estimators find the force and hold the cart at the origin.
  CartpoleScenarioOptions o;
  o.wind_force = 2.0;
  const AdaptiveMpcScenario s = MakeCartpoleAdaptiveScenario(o);
  ASSERT_EQ(s.model->np(), 4);
  EXPECT_FALSE(RunClosedLoop(s, AdaptiveController::kFixedWrong).success);
  EXPECT_TRUE(RunClosedLoop(s, AdaptiveController::kOracle).success);
  for (auto controller : {AdaptiveController::kTwoStage, AdaptiveController::kJoint}) {
    const ClosedLoopResult r = RunClosedLoop(s, controller);
    EXPECT_TRUE(r.success) << r.controller;
    EXPECT_NEAR(r.trace.back().theta_estimate[3], 2.0, 1e-3) << r.controller;
  }
}

TEST(AdaptiveMpc, QuadrotorWithAnUnknownPayload) {
  // 0.7 kg flown on a 0.468 kg belief: the wrong model settles low and fails, both estimators
  // find the mass and hover at the goal — with the full solve and with one iteration per step.
  AdaptiveMpcScenario s = MakeQuadrotorAdaptiveScenario();
  EXPECT_FALSE(RunClosedLoop(s, AdaptiveController::kFixedWrong).success);
  for (int budget : {s.planner.max_iterations, 1}) {
    s.planner.max_iterations = budget;
    for (auto controller : {AdaptiveController::kTwoStage, AdaptiveController::kJoint}) {
      const ClosedLoopResult r = RunClosedLoop(s, controller);
      EXPECT_TRUE(r.success) << r.controller << ", " << budget << " iterations per step";
      EXPECT_LT(r.theta_error_second_half, 1e-3) << r.controller << ", " << budget << " iterations per step";
    }
  }
}

TEST(AdaptiveMpc, OneIterationPerStepIsEnoughForTheJointPddp) {
  // A real-time-iteration budget: one PDDP iteration per control step, warm-started from the
  // shifted plan and θ̂, the rest carried to the next step. On the noisy cart-pole the joint
  // controller still balances the pole with θ within 5 % over the second half.
  CartpoleScenarioOptions o;
  o.measurement_noise = 0.01;
  AdaptiveMpcScenario s = MakeCartpoleAdaptiveScenario(o);
  s.planner.max_iterations = 1;
  const ClosedLoopResult r = RunClosedLoop(s, AdaptiveController::kJoint);
  EXPECT_TRUE(r.success);
  EXPECT_LT(r.theta_error_second_half, 0.05);
  EXPECT_EQ(r.estimator_failures, 0);
}

TEST(AdaptiveMpc, BadScenariosNameTheField) {
  auto field_of = [](const AdaptiveMpcScenario& s) {
    try {
      RunClosedLoop(s, AdaptiveController::kJoint);
    } catch (const InvalidProblemError& e) {
      return e.field();
    }
    return std::string();
  };
  AdaptiveMpcScenario s = MakeCartpoleAdaptiveScenario({0.0, 0.0, 1, 5});
  s.measurement_weight = Vector::Ones(3);
  EXPECT_EQ(field_of(s), "measurement_weight");
  s = MakeCartpoleAdaptiveScenario({0.0, 0.0, 1, 5});
  s.theta_initial = Vector::Ones(2);
  EXPECT_EQ(field_of(s), "theta_true");
  s = MakeCartpoleAdaptiveScenario({0.0, 0.0, 1, 5});
  s.success = nullptr;
  EXPECT_EQ(field_of(s), "success");
}

}  // namespace
}  // namespace ocp
