// The DDP family's μ schedule after accepted steps (solvers/ddp/regularization_schedule.h).
#include "ddp/regularization_schedule.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ocp::pddp {
namespace {

constexpr double kLong = 1.0, kShort = 1.0 / 1024, kMiddle = 0.25;  // ε above, below and between the thresholds

RegularizationSchedule Schedule(double min_factor) {
  return RegularizationSchedule(10.0, min_factor, 1e-12, 1e10, 0.5, 0.01);
}

TEST(RegularizationSchedule, WithAFixedFactorIsCrocoddylsRule) {
  RegularizationSchedule s = Schedule(10.0);
  double mu = 100.0;
  for (int cycle = 0; cycle < 5; ++cycle) {  // the two-cycle it does not break
    s.AfterAcceptedStep(kShort, mu);
    EXPECT_DOUBLE_EQ(mu, 1000.0);
    s.AfterAcceptedStep(kLong, mu);
    EXPECT_DOUBLE_EQ(mu, 100.0);
  }
  s.AfterAcceptedStep(kMiddle, mu);
  EXPECT_DOUBLE_EQ(mu, 100.0) << "a step between the thresholds leaves μ";
  mu = 5e-12;
  s.AfterAcceptedStep(kLong, mu);
  EXPECT_EQ(mu, 0.0) << "below min_regularization μ is 0";
  s.AfterAcceptedStep(kShort, mu);
  EXPECT_DOUBLE_EQ(mu, 1e-12) << "from 0 an increase starts at min_regularization";
  mu = 5e9;
  s.AfterAcceptedStep(kShort, mu);
  EXPECT_DOUBLE_EQ(mu, 1e10) << "capped at max_regularization";
}

TEST(RegularizationSchedule, ATwoCycleClosesOntoAMuBetweenTheRungs) {
  RegularizationSchedule s = Schedule(1.5);
  double mu = 100.0;
  s.AfterAcceptedStep(kShort, mu);
  EXPECT_DOUBLE_EQ(mu, 1000.0) << "the first move has the full factor";
  s.AfterAcceptedStep(kLong, mu);  // a reversal: √10
  EXPECT_NEAR(mu, 1000.0 / std::sqrt(10.0), 1e-9);
  double low = mu, high = mu;
  for (int i = 0; i < 10; ++i) {
    s.AfterAcceptedStep(i % 2 == 0 ? kShort : kLong, mu);
    low = std::min(low, mu);
    high = std::max(high, mu);
  }
  EXPECT_DOUBLE_EQ(s.factor(), 1.5) << "refined down to the floor";
  EXPECT_GT(low, 100.0);
  EXPECT_LT(high, 1000.0) << "μ stays strictly between the rungs it had alternated on";
  EXPECT_LT(high / low, 1.5 * 1.5 + 1e-12);
}

TEST(RegularizationSchedule, TwoMovesTheSameWayRestoreTheFullFactor) {
  RegularizationSchedule s = Schedule(1.5);
  double mu = 100.0;
  s.AfterAcceptedStep(kShort, mu);
  s.AfterAcceptedStep(kLong, mu);
  s.AfterAcceptedStep(kShort, mu);
  ASSERT_LT(s.factor(), 10.0);
  const double before = mu;
  s.AfterAcceptedStep(kShort, mu);  // up again: μ is travelling
  EXPECT_DOUBLE_EQ(s.factor(), 10.0);
  EXPECT_DOUBLE_EQ(mu, before * 10.0);
  s.NoteIncrease();  // a rejected step's increase counts as a move up
  EXPECT_DOUBLE_EQ(s.factor(), 10.0);
  s.AfterAcceptedStep(kLong, mu);
  EXPECT_NEAR(s.factor(), std::sqrt(10.0), 1e-12);
  s.Reset();
  EXPECT_DOUBLE_EQ(s.factor(), 10.0);
}

}  // namespace
}  // namespace ocp::pddp
