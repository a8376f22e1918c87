// Switching-time optimisation: the multi-mode transformation (ocp/switching_time.h) against the
// published EXP0 optimum and against the single-parameter switched_lq, derivatives of every STO
// task with respect to the mode durations against finite differences, PDDP-AL against Ipopt on
// every STO task, and the Lift+Cruise transition's end conditions and angle of attack.
#include "ocp/switching_time.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ddp/augmented_lagrangian.h"
#include "ddp/pddp_solver.h"
#include "ipopt/ipopt_solver.h"
#include "ocp/derivative_check.h"
#include "ocp/shooting_form.h"
#include "problems/cartpole_sto.h"
#include "problems/lift_cruise.h"
#include "problems/quadrotor_sto.h"
#include "problems/switched_lq.h"
#include "problems/switched_lq_sto.h"
#include "sqp/sqp_solver.h"

namespace ocp {
namespace {

SolveReport TightIpopt(const Problem& p) {
  IpoptOptions o;
  o.tolerance = 1e-10;
  return IpoptSolver(p, o).Solve();
}

TEST(SwitchingTime, Exp0DurationsReachThePublishedOptimumAndMatchTheSwitchTimeForm) {
  const tasks::SwitchedLqConstants c;
  const int T = 400;
  const Problem sto = tasks::MakeSwitchedLqSto({T});
  const SolveReport al = AugmentedLagrangianSolver(sto).Solve();
  const SolveReport ipopt = TightIpopt(sto);
  ASSERT_EQ(al.status, SolveStatus::kConverged) << al.reason;
  ASSERT_EQ(ipopt.status, SolveStatus::kConverged) << ipopt.reason;
  std::printf("EXP0 T=%d: PDDP-AL d = (%.8f, %.8f) J = %.9f; Ipopt d1 = %.8f J = %.9f\n", T, al.theta[0],
              al.theta[1], al.cost, ipopt.theta[0], ipopt.cost);
  EXPECT_NEAR(al.theta[0], c.reference_switch_time, 1e-3);
  EXPECT_NEAR(al.cost, c.reference_cost, 1e-3 * c.reference_cost);
  EXPECT_NEAR(al.theta[0] + al.theta[1], 2.0, 1e-8);
  EXPECT_NEAR(al.theta[0], ipopt.theta[0], 1e-6);
  EXPECT_NEAR(al.cost, ipopt.cost, 1e-6 * ipopt.cost);
  // The same discretisation as switched_lq (θ = t1, the same quadrature of the cost): the same optimum.
  const SolveReport single = PddpSolver(tasks::MakeSwitchedLq({T})).Solve();
  ASSERT_EQ(single.status, SolveStatus::kConverged) << single.reason;
  EXPECT_NEAR(al.theta[0], single.theta[0], 1e-6);
  EXPECT_NEAR(al.cost, single.cost, 1e-7 * single.cost);
  // The total time as a penalty instead: plain PDDP, within O(1/w) of the constrained optimum.
  SwitchingTimeDefinition soft = tasks::MakeSwitchedLqStoDefinition({T});
  soft.total_time_rule = TotalTimeRule::kPenalty;
  soft.total_time_penalty = 1e8;
  const SolveReport penalty = PddpSolver(MakeSwitchingTimeProblem(soft)).Solve();
  ASSERT_EQ(penalty.status, SolveStatus::kConverged) << penalty.reason;
  EXPECT_NEAR(penalty.theta[0], al.theta[0], 1e-6);
  EXPECT_NEAR(penalty.theta[0] + penalty.theta[1], 2.0, 1e-6);
}

std::vector<SwitchingTimeDefinition> AllStoDefinitions() {
  return {tasks::MakeSwitchedLqStoDefinition(), tasks::MakeCartpoleStoDefinition(),
          tasks::MakeQuadrotorStoDefinition(), tasks::MakeLiftCruiseDefinition(),
          tasks::MakeLiftCruiseLandingDefinition()};
}

// Every mode's first stage (which, after the first mode, carries the previous mode's end cost),
// a stage inside a mode, the terminal cost and the total-time constraint.
TEST(SwitchingTime, DerivativesWithRespectToDurationsMatchFiniteDifferences) {
  for (const SwitchingTimeDefinition& d : AllStoDefinitions()) {
    const Problem p = MakeSwitchingTimeProblem(d);
    // States of the guess's rollout, controls off the guess: away from equilibria (hover thrust
    // keeps the quadrotor at rest, where ∂x⁺/∂d = d f = 0) without rolling the perturbation out
    // (open loop it can take the landing vehicle 200 m under ground, where costs of 1e7 leave
    // finite differences no digits).
    Matrix X, U = p.initial_controls();
    const Vector theta = p.nominal_theta();
    ASSERT_TRUE(ShootingForm(p).Rollout(U, theta, X)) << d.name;
    for (int t = 0; t < U.cols(); ++t) U.col(t).array() += 0.05 * std::sin(0.3 * t + 1.0);
    const std::vector<int> starts = ModeStartStages(d);
    const auto steps = ParameterScaledSteps(p.nx() + p.nu(), theta);
    for (size_t i = 0; i < d.modes.size(); ++i) {
      for (int t : {starts[i], starts[i] + 1}) {
        const Vector lambda = Vector::LinSpaced(p.nx(), -1.0, 1.0);
        const auto dyn = CheckDynamicsDerivatives(p.dynamics(t), X.col(t), U.col(t), theta, lambda, steps);
        const auto cost = CheckCostDerivatives(p.stage_cost(t), X.col(t), U.col(t), theta, steps);
        EXPECT_LT(dyn.first_order_error, 1e-6) << d.name << " t=" << t << " " << dyn.Summary();
        EXPECT_LT(dyn.second_order_error, 1e-4) << d.name << " t=" << t << " " << dyn.Summary();
        EXPECT_LT(cost.first_order_error, 1e-6) << d.name << " t=" << t << " " << cost.Summary();
        EXPECT_LT(cost.second_order_error, 1e-4) << d.name << " t=" << t << " " << cost.Summary();
        // The durations really enter: ∂x⁺/∂d_i ≠ 0 for the stage's own mode.
        EXPECT_GT(dyn.model_first.col(p.nx() + p.nu() + static_cast<int>(i)).norm(), 0.0) << d.name << " t=" << t;
        if (const ConstraintModel* path = p.path_constraint(t)) {  // a mode's path inequality
          const auto g = CheckConstraintDerivatives(*path, X.col(t), U.col(t), theta, Vector::Ones(path->nc()), steps);
          EXPECT_LT(g.first_order_error, 1e-6) << d.name << " t=" << t << " " << g.Summary();
          EXPECT_LT(g.second_order_error, 1e-4) << d.name << " t=" << t << " " << g.Summary();
        }
      }
    }
    const auto terminal = CheckCostDerivatives(p.terminal_cost(), X.col(p.horizon()), Vector(), theta,
                                               ParameterScaledSteps(p.nx(), theta));
    EXPECT_LT(terminal.first_order_error, 1e-6) << d.name << " " << terminal.Summary();
    EXPECT_LT(terminal.second_order_error, 1e-4) << d.name << " " << terminal.Summary();
    ASSERT_TRUE(p.has_terminal_constraint());
    Vector c(1);
    Matrix J(1, p.nx() + p.np());
    p.terminal_constraint().Jacobian(X.col(p.horizon()), Vector(), theta, c, J);
    EXPECT_NEAR(c[0], theta.head(d.modes.size()).sum() - d.total_time, 1e-12);
    EXPECT_EQ(J.rightCols(p.np()).sum(), static_cast<double>(d.modes.size()));
  }
}

// PDDP-AL and Ipopt from the same guess: the same cost and durations.
TEST(SwitchingTime, PddpAndIpoptAgreeOnEveryStoTask) {
  for (const SwitchingTimeDefinition& d : {tasks::MakeCartpoleStoDefinition(), tasks::MakeQuadrotorStoDefinition(),
                                           tasks::MakeLiftCruiseDefinition(), tasks::MakeLiftCruiseLandingDefinition()}) {
    const Problem p = MakeSwitchingTimeProblem(d);
    const SolveReport al = AugmentedLagrangianSolver(p).Solve();
    const SolveReport ipopt = TightIpopt(p);
    ASSERT_EQ(al.status, SolveStatus::kConverged) << d.name << ": " << al.reason;
    ASSERT_EQ(ipopt.status, SolveStatus::kConverged) << d.name << ": " << ipopt.reason;
    std::printf("%s: PDDP-AL J = %.9f (%d it), Ipopt J = %.9f; d1 = %.6f / %.6f\n", d.name.c_str(), al.cost,
                al.iterations, ipopt.cost, al.theta[0], ipopt.theta[0]);
    EXPECT_NEAR(al.cost, ipopt.cost, 1e-6 * std::abs(ipopt.cost)) << d.name;
    for (size_t i = 0; i < d.modes.size(); ++i) EXPECT_NEAR(al.theta[i], ipopt.theta[i], 1e-4) << d.name << " d" << i;
    EXPECT_NEAR(al.theta.head(d.modes.size()).sum(), d.total_time, 1e-7) << d.name;
  }
}

// SwitchingTimeDefinition::initial_states reaches the transcription solvers. On the cart-pole
// STO it decides the minimum (problems/cartpole_sto.h): from the rollout of zero force Ipopt, the
// SQP and PDDP-AL converge to J = 12.519, where the pole falls during the balance mode and is
// swung up a second time; from the manoeuvre as the state guess Ipopt and the SQP both reach
// J = 2.254, and the pole stays up.
TEST(SwitchingTime, CartpoleStoFromTheManoeuvreAsStateGuessStaysUpInTheBalanceMode) {
  const SwitchingTimeDefinition d = tasks::MakeCartpoleStoStateGuessDefinition();
  const std::vector<int> starts = ModeStartStages(d);
  const int T = starts.back();
  const Problem p = MakeSwitchingTimeProblem(d);
  ASSERT_EQ(p.initial_states().cols(), T + 1);
  EXPECT_EQ(p.initial_states(), d.initial_states);
  const SolveReport ipopt = TightIpopt(p);
  const SolveReport sqp = SqpSolver(p).Solve();
  ASSERT_EQ(ipopt.status, SolveStatus::kConverged) << ipopt.reason;
  ASSERT_EQ(sqp.status, SolveStatus::kConverged) << sqp.reason;
  std::printf("cartpole_sto from the manoeuvre guess: Ipopt J = %.9f (%d it), SQP J = %.9f (%d it); d1 = %.6f\n",
              ipopt.cost, ipopt.iterations, sqp.cost, sqp.iterations, ipopt.theta[0]);
  EXPECT_NEAR(sqp.cost, ipopt.cost, 1e-6 * ipopt.cost);
  EXPECT_NEAR(sqp.theta[0], ipopt.theta[0], 1e-4);
  EXPECT_LT(ipopt.cost, 3.0);
  for (int t = starts[1]; t <= T; ++t) EXPECT_LT(std::abs(ipopt.states(1, t)), 0.25) << "stage " << t;

  SwitchingTimeDefinition bad = d;
  bad.initial_states = Matrix::Zero(4, 3);
  try {
    MakeSwitchingTimeProblem(bad);
    ADD_FAILURE() << "a 4 x 3 state guess accepted for T = " << T;
  } catch (const InvalidProblemError& e) {
    EXPECT_EQ(e.field(), "initial_states");
  }
}

TEST(SwitchingTime, LiftCruiseTransitionMeetsItsEndConditionsWithinTheLiftModel) {
  const tasks::LiftCruiseConstants c;
  const SwitchingTimeDefinition d = tasks::MakeLiftCruiseDefinition();
  const SolveReport r = TightIpopt(MakeSwitchingTimeProblem(d));
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
  const std::vector<int> starts = ModeStartStages(d);
  // End of take-off: at altitude, hardly moving sideways. End of transition: cruise.
  const Vector takeoff_end = r.states.col(starts[1]), transition_end = r.states.col(starts[2]);
  std::printf("lift_cruise: d = (%.3f, %.3f, %.3f) s; end of take-off z = %.3f, vx = %.3f; end of transition z = %.3f, "
              "vx = %.3f, vz = %.4f\n",
              r.theta[0], r.theta[1], r.theta[2], takeoff_end[1], takeoff_end[2], transition_end[1], transition_end[2],
              transition_end[3]);
  EXPECT_NEAR(takeoff_end[1], c.cruise_altitude, 1.0);
  EXPECT_LT(std::abs(takeoff_end[2]), 0.5);
  EXPECT_NEAR(transition_end[1], c.cruise_altitude, 1.0);
  EXPECT_NEAR(transition_end[2], c.cruise_speed, 0.5);
  EXPECT_LT(std::abs(transition_end[3]), 0.1);
  // The wing is inside its linear range wherever it carries load; the ground is respected.
  double worst_alpha = 0.0;
  for (int t = 0; t <= r.states.cols() - 1; ++t) {
    EXPECT_GE(r.states(1, t), -1e-6) << "t=" << t;
    if (tasks::LiftCruiseAirspeed(r.states.col(t)) >= 20.0)
      worst_alpha = std::max(worst_alpha, std::abs(std::asin(tasks::LiftCruiseSinAngleOfAttack(r.states.col(t)))));
  }
  std::printf("lift_cruise: largest |alpha| above 20 m/s = %.2f deg\n", worst_alpha * 180.0 / M_PI);
  EXPECT_LE(worst_alpha, c.max_angle_of_attack + 0.5 * M_PI / 180.0);  // a soft limit (see lift_cruise.h)
  // Cruise is wing-borne: the lift rotors are off (their bound is zero) and the vehicle holds
  // altitude at cruise speed.
  EXPECT_LE(r.controls.row(0).segment(starts[2], d.modes[2].stages).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(r.states(2, starts[3]), c.cruise_speed, 0.5);
}

// Cruise → transition → hover → vertical landing: on the pad, on the ground, slowly; the altitude
// corridor (a hard path inequality) and the climb-rate bound hold; the wing stays in its linear
// range wherever it carries load; each mode uses only its actuators.
TEST(SwitchingTime, LiftCruiseLandingTouchesDownOnThePad) {
  const tasks::LiftCruiseConstants c;
  const tasks::LiftCruiseLandingConstants l;
  const SwitchingTimeDefinition d = tasks::MakeLiftCruiseLandingDefinition();
  const Problem p = MakeSwitchingTimeProblem(d);
  const SolveReport r = TightIpopt(p);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.reason;
  const std::vector<int> starts = ModeStartStages(d);
  const Vector transition_end = r.states.col(starts[2]), hover_end = r.states.col(starts[3]),
               touchdown = r.states.col(p.horizon());
  std::printf("lift_cruise_landing: d = (%.3f, %.3f, %.3f, %.3f) s; end of transition z = %.2f, vx = %.3f; hover end "
              "x = %.2f, z = %.2f; touch-down x = %.2f, z = %.3f, vz = %.3f\n",
              r.theta[0], r.theta[1], r.theta[2], r.theta[3], transition_end[1], transition_end[2], hover_end[0],
              hover_end[1], touchdown[0], touchdown[1], touchdown[3]);
  EXPECT_NEAR(transition_end[2], 0.0, 0.5);  // slowed to a stop ...
  EXPECT_NEAR(transition_end[1], c.cruise_altitude, 1.0);  // ... at altitude
  EXPECT_NEAR(hover_end[0], l.pad_position, 1.0);
  EXPECT_NEAR(hover_end[1], l.hover_altitude, 0.5);
  EXPECT_NEAR(touchdown[0], l.pad_position, 0.5);
  EXPECT_NEAR(touchdown[1], 0.0, 0.05);
  EXPECT_LE(std::abs(touchdown[3]), l.touchdown_speed);
  EXPECT_LE(std::abs(touchdown[2]), 0.2);
  EXPECT_LT(r.max_bound_violation, 1e-6);  // the corridor, the climb rate, the ground, the pitch
  for (int t = 0; t < starts[2]; ++t) {
    EXPECT_GE(r.states(1, t), l.corridor_lowest - 1e-6) << "t=" << t;
    EXPECT_LE(r.states(1, t), l.corridor_highest + 1e-6) << "t=" << t;
  }
  double worst_alpha = 0.0;
  for (int t = 0; t <= p.horizon(); ++t)
    if (tasks::LiftCruiseAirspeed(r.states.col(t)) >= 20.0)
      worst_alpha = std::max(worst_alpha, std::abs(std::asin(tasks::LiftCruiseSinAngleOfAttack(r.states.col(t)))));
  std::printf("lift_cruise_landing: largest |alpha| above 20 m/s = %.2f deg\n", worst_alpha * 180.0 / M_PI);
  EXPECT_LE(worst_alpha, c.max_angle_of_attack + 0.5 * M_PI / 180.0);
  // Wing-borne cruise has the rotors off; hover and landing have the pusher off.
  EXPECT_LE(r.controls.row(0).head(starts[1]).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LE(r.controls.row(1).tail(p.horizon() - starts[2]).cwiseAbs().maxCoeff(), 1e-6);
}

// From a poor landing guess (constant controls per mode; the vehicle overshoots the pad by
// 370 m), full-second-order PDDP's first Q_uu is indefinite beyond max_regularization (V'_x of
// ~1e5 times the dynamics' curvature); with the Gauss-Newton fallback the iteration goes on.
TEST(SwitchingTime, GaussNewtonFallbackRescuesAnIndefiniteFirstIteration) {
  SwitchingTimeDefinition d = tasks::MakeLiftCruiseLandingDefinition();
  d.durations << 20.0, 20.0, 8.0, 12.0;
  const std::vector<int> starts = ModeStartStages(d);
  const Vector per_mode[] = {(Vector(3) << 0.0, 0.1, 0.0).finished(), (Vector(3) << 0.6, 0.0, 0.0).finished(),
                             (Vector(3) << 1.0, 0.0, 0.0).finished(), (Vector(3) << 0.95, 0.0, 0.0).finished()};
  for (int mode = 0; mode < 4; ++mode)
    for (int t = starts[mode]; t < starts[mode + 1]; ++t) d.initial_controls.col(t) = per_mode[mode];
  const Problem p = MakeSwitchingTimeProblem(d);
  AugmentedLagrangianOptions o;
  o.max_outer_iterations = 1;
  o.inner.max_iterations = 3;
  o.inner.gauss_newton_fallback = false;
  const SolveReport strict = AugmentedLagrangianSolver(p, o).Solve();
  EXPECT_EQ(strict.status, SolveStatus::kNumericalFailure) << strict.reason;
  EXPECT_NE(strict.reason.find("not positive definite"), std::string::npos) << strict.reason;
  o.inner.gauss_newton_fallback = true;
  const SolveReport rescued = AugmentedLagrangianSolver(p, o).Solve();
  EXPECT_TRUE(rescued.usable()) << rescued.reason;
  EXPECT_GE(rescued.fallback_iterations, 1);
  EXPECT_LT(rescued.cost, rescued.initial_cost);
  EXPECT_NE(rescued.reason.find("Gauss-Newton"), std::string::npos) << rescued.reason;
}

// Gauss-Newton drops V'_x·F_zz, and with it ∂²F/∂u∂d = Δτ f_u where a duration d scales time:
// the θ step was a damped gradient's (switched_lq_sto: 2681 iterations, quadrotor_sto 4007).
// Keeping the θ columns of that contraction (PddpOptions::theta_curvature) restores it; the
// optimum is full PDDP-AL's.
TEST(SwitchingTime, GaussNewtonWithTheDurationsCurvatureConvergesLikeFullPddp) {
  for (const SwitchingTimeDefinition& d : {tasks::MakeSwitchedLqStoDefinition(), tasks::MakeQuadrotorStoDefinition()}) {
    SCOPED_TRACE(d.name);
    const Problem p = MakeSwitchingTimeProblem(d);
    const SolveReport full = AugmentedLagrangianSolver(p).Solve();
    AugmentedLagrangianOptions o;
    o.inner.second_order = PddpOptions::SecondOrder::kGaussNewton;
    o.inner.theta_curvature = true;
    const SolveReport curved = AugmentedLagrangianSolver(p, o).Solve();
    o.inner.theta_curvature = false;
    o.inner.max_iterations = 300;  // per inner solve (by default the quadrotor's takes 5 s)
    const SolveReport plain = AugmentedLagrangianSolver(p, o).Solve();
    ASSERT_EQ(full.status, SolveStatus::kConverged) << full.reason;
    ASSERT_EQ(curved.status, SolveStatus::kConverged) << curved.reason;
    EXPECT_NEAR(curved.cost, full.cost, 1e-7 * std::abs(full.cost));
    EXPECT_LE((curved.theta - full.theta).cwiseAbs().maxCoeff(), 1e-5);
    EXPECT_LE(curved.iterations, 100);
    EXPECT_GT(plain.iterations, 10 * curved.iterations) << plain.reason;
  }
}

TEST(SwitchingTime, StageTimesAndBadDefinitions) {
  const SwitchingTimeDefinition d = tasks::MakeQuadrotorStoDefinition({30});
  const Vector durations = (Vector(3) << 0.5, 1.0, 1.5).finished();
  const Vector times = StageTimes(d, durations);
  const std::vector<int> starts = ModeStartStages(d);
  EXPECT_EQ(times.size(), 31);
  EXPECT_DOUBLE_EQ(times[starts[1]], 0.5);
  EXPECT_DOUBLE_EQ(times[starts[2]], 1.5);
  EXPECT_DOUBLE_EQ(times[30], 3.0);
  auto field_of = [](SwitchingTimeDefinition bad) {
    try {
      MakeSwitchingTimeProblem(bad);
    } catch (const InvalidProblemError& e) {
      return e.field();
    }
    return std::string();
  };
  SwitchingTimeDefinition bad = d;
  bad.durations = Vector::Ones(2);
  EXPECT_EQ(field_of(bad), "durations");
  bad = d;
  bad.durations[1] = 0.0;
  EXPECT_EQ(field_of(bad), "durations[1]");
  bad = d;
  bad.total_time = 0.1;
  EXPECT_EQ(field_of(bad), "total_time");
  bad = d;
  bad.modes.clear();
  EXPECT_EQ(field_of(bad), "modes");
  bad = d;
  bad.physical_parameters = Vector::Ones(1);
  EXPECT_EQ(field_of(bad), "physical_parameters");
}

}  // namespace
}  // namespace ocp
