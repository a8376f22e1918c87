// Closed-loop adaptive MPC on the cartpole scenario (fixed seed, noiseless): DDP-MPC on the wrong
// model fails; PDDP joint estimation-and-planning and the oracle succeed; the estimators recover
// θ_true. Lost measurements keep the loop running; bad scenarios name the field. Asserts on
// success flags and parameter errors, never on time.
#include "mpc/adaptive_mpc.h"

#include <gtest/gtest.h>

#include "mpc/cartpole_scenario.h"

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
