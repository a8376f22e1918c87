// The MuJoCo ant as a black-box model: the raw-coordinate step's finite differences against
// MuJoCo's own mjd_transitionFD; the tangent-space chart (round trip, SO(3)'s inverse right
// Jacobian) and the tangent model's Jacobian (MuJoCo's transition differences chained over a
// stage) against differences of its step; a short PDDP solve; the torso mass recovered by an
// estimation window and by the closed-loop MHE. Skipped, with the reason, when the build has no
// MuJoCo.
#include "problems/ant.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <string>

#include "ceres/ceres_estimator.h"
#include "ddp/pddp_solver.h"
#include "mpc/ant_scenario.h"
#include "ocp/finite_difference.h"
#include "ocp/least_squares_form.h"
#include "ocp/shooting_form.h"

namespace ocp {
namespace {

#define SKIP_WITHOUT_MUJOCO() \
  if (!tasks::HaveMujoco()) GTEST_SKIP() << "MuJoCo not found at configure time (install libmujoco-dev and reconfigure)"

double RelativeError(const Matrix& a, const Matrix& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

// Our Jacobian of one MuJoCo step against mjd_transitionFD, on the blocks where both use the
// same coordinates: velocities (rows and columns) and controls; hinge angles and the torso
// position (rows, against the controls).
void CompareWithMujoco(const Vector& x, const Vector& u, double mass, double tolerance) {
  const tasks::AntConstants c;
  const auto f = tasks::MakeAntDynamics(1);
  Vector next(f->nx());
  Matrix J(f->nx(), f->nz()), A, B;
  f->Jacobian(x, u, Vector::Constant(1, mass), next, J);
  tasks::AntTransitionFD(x, u, mass, 1e-6, A, B);
  const int nq = c.nq, nv = c.nv, nx = nq + nv;
  EXPECT_LT(RelativeError(J.block(nq, nq, nv, nv), A.block(nv, nv, nv, nv)), tolerance) << "d qvel+ / d qvel";
  EXPECT_LT(RelativeError(J.block(nq, nx, nv, c.nu), B.block(nv, 0, nv, c.nu)), tolerance) << "d qvel+ / d u";
  EXPECT_LT(RelativeError(J.block(7, nx, 8, c.nu), B.block(6, 0, 8, c.nu)), tolerance) << "d hinge+ / d u";
  EXPECT_LT(RelativeError(J.block(0, nx, 3, c.nu), B.block(0, 0, 3, c.nu)), tolerance) << "d position+ / d u";
  EXPECT_GT(B.block(nv, 0, nv, c.nu).cwiseAbs().maxCoeff(), 1e-3);  // the controls act
}

TEST(Ant, FiniteDifferencesAgreeWithMujocosTransitionDerivatives) {
  SKIP_WITHOUT_MUJOCO();
  const Vector standing = tasks::AntStandingState();
  const Vector u = Vector::LinSpaced(8, -0.6, 0.6);
  CompareWithMujoco(standing, u, 2.0, 1e-4);  // on the ground, four contacts
  Vector moving = standing;
  moving.segment(15, 3) << 0.2, -0.1, 0.0;
  CompareWithMujoco(moving, -u, 3.0, 1e-4);
}

// An unstable state (joint rates of 1e12 rad/s) makes MuJoCo warn: the warning is collected
// for the CLI to report, and no MUJOCO_LOG.TXT appears in the working directory.
TEST(Ant, SimulationWarningsAreCollectedNotLogged) {
  SKIP_WITHOUT_MUJOCO();
  const auto step = tasks::MakeAntStep(1);
  tasks::TakeMujocoWarnings();  // forget earlier ones
  std::filesystem::remove("MUJOCO_LOG.TXT");
  Vector x = tasks::AntStandingState();
  x.tail(8).setConstant(1e12);
  Vector next(29);
  step->Evaluate(x, Vector::Zero(8), Vector::Constant(1, 2.0), next);
  const std::string warnings = tasks::TakeMujocoWarnings();
  EXPECT_NE(warnings.find("MuJoCo: "), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("unstable"), std::string::npos) << warnings;
  EXPECT_EQ(tasks::TakeMujocoWarnings(), "");  // taken once
  EXPECT_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
}

TEST(Ant, ContactFreeStepIsSmooth) {
  SKIP_WITHOUT_MUJOCO();
  Vector air = tasks::AntStandingState();
  air[2] = 2.0;  // legs in the air: no contact within one stage
  const Vector u = Vector::Constant(8, 0.3), theta = Vector::Constant(1, 2.0);
  FiniteDifferenceOptions forward;
  forward.scheme = FiniteDifferenceOptions::Scheme::kForward;
  forward.second_order = false;
  const FiniteDifferenceDynamics forward_fd(tasks::MakeAntStep(1), forward);
  const auto central = tasks::MakeAntDynamics(1);
  Vector next(29);
  Matrix Jf(29, 38), Jc(29, 38);
  forward_fd.Jacobian(air, u, theta, next, Jf);
  central->Jacobian(air, u, theta, next, Jc);
  EXPECT_LT(RelativeError(Jf, Jc), 1e-5);  // O(h) forward vs O(h²) central: agree where smooth
  CompareWithMujoco(air, u, 2.0, 1e-6);
}

// The tangent-space chart: raw → tangent → raw is the identity (the quaternion up to sign), and
// ξ = 0 is q_ref.
TEST(AntTangent, ChartRoundTrip) {
  SKIP_WITHOUT_MUJOCO();
  const Vector standing = tasks::AntStandingState();
  const Vector q_ref = standing.head(15);
  Vector raw = standing;
  Eigen::Quaterniond turn(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()));
  Eigen::Quaterniond q(raw[3], raw[4], raw[5], raw[6]);
  q = q * turn;
  raw.segment(3, 4) << q.w(), q.x(), q.y(), q.z();
  raw.segment(0, 3) += Eigen::Vector3d(0.4, -0.2, 0.1);
  raw.segment(7, 8) += Vector::LinSpaced(8, -0.3, 0.3);
  raw.tail(14) = Vector::LinSpaced(14, -1.0, 1.0);
  const Vector x = tasks::AntTangentState(raw, q_ref);
  ASSERT_EQ(x.size(), 28);
  EXPECT_NEAR(x.segment(3, 3).norm(), 0.7, 1e-12);  // the rotation vector of `turn`
  EXPECT_LT((x.segment(0, 3) - Eigen::Vector3d(0.4, -0.2, 0.1)).norm(), 1e-12);
  const Vector back = tasks::AntRawState(x, q_ref);
  EXPECT_LT((back - raw).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(tasks::AntTangentState(standing, q_ref).head(14).norm(), 1e-14);
  EXPECT_THROW(tasks::AntTangentState(x, q_ref), InvalidProblemError);  // 28 entries is not raw
}

// log(exp(φ) exp(δ)) = φ + J_r(φ)⁻¹ δ + O(δ²), measured through the chart with Eigen's
// quaternions (an independent route), at small and large angles.
TEST(AntTangent, InverseRightJacobianMatchesTheChart) {
  SKIP_WITHOUT_MUJOCO();
  const Vector q_ref = tasks::AntStandingState().head(15);
  for (const double angle : {1e-6, 0.009, 0.011, 0.3, 2.5}) {
    const Eigen::Vector3d phi = angle * Eigen::Vector3d(0.6, 0.0, -0.8);
    Vector x = Vector::Zero(28);
    x.segment(3, 3) = phi;
    const Vector raw = tasks::AntRawState(x, q_ref);
    const Eigen::Quaterniond q(raw[3], raw[4], raw[5], raw[6]);
    Eigen::Matrix3d numeric;
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      Vector plus = raw, minus = raw;
      const Eigen::Quaterniond qp = q * Eigen::Quaterniond(Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(j)));
      const Eigen::Quaterniond qm = q * Eigen::Quaterniond(Eigen::AngleAxisd(-h, Eigen::Vector3d::Unit(j)));
      plus.segment(3, 4) << qp.w(), qp.x(), qp.y(), qp.z();
      minus.segment(3, 4) << qm.w(), qm.x(), qm.y(), qm.z();
      numeric.col(j) = (tasks::AntTangentState(plus, q_ref) - tasks::AntTangentState(minus, q_ref)).segment(3, 3) / (2 * h);
    }
    EXPECT_LT((tasks::InverseRightJacobianSO3(phi) - numeric).cwiseAbs().maxCoeff(), 1e-7) << "angle " << angle;
  }
}

// The tangent model's Jacobian (MuJoCo's per-step transition differences chained over the stage
// and mapped to the chart) against the project's central differences of the same tangent step,
// with the torso turned so that the chart map matters: in the air (smooth) and on the ground.
TEST(AntTangent, JacobianAgreesWithDifferencesOfTheStep) {
  SKIP_WITHOUT_MUJOCO();
  const tasks::AntTask task = tasks::MakeAntTask();
  FiniteDifferenceOptions fd;
  fd.scheme = FiniteDifferenceOptions::Scheme::kCentral;
  fd.relative_step = 1e-6;
  fd.second_order = false;
  const FiniteDifferenceDynamics differences(task.dynamics, fd);
  const Vector u = Vector::LinSpaced(8, -0.6, 0.6), theta = Vector::Constant(1, 2.5);
  struct Case {
    const char* name;
    double height;  // ξ_z
    double tolerance;
  };
  for (const Case& c : {Case{"in the air", 1.5, 1e-6}, Case{"on the ground", 0.0, 1e-4}}) {
    Vector x = task.x0;
    x[2] = c.height;
    x.segment(3, 3) << 0.05, -0.1, 0.3;  // turned 0.33 rad
    x.segment(14, 3) << 0.2, -0.1, 0.0;
    Vector next(28), next_fd(28), next_eval(28);
    Matrix J(28, 37), J_fd(28, 37);
    task.dynamics->Jacobian(x, u, theta, next, J);
    differences.Jacobian(x, u, theta, next_fd, J_fd);
    task.dynamics->Evaluate(x, u, theta, next_eval);
    EXPECT_LT((next - next_eval).cwiseAbs().maxCoeff(), 1e-14) << c.name;
    EXPECT_LT(RelativeError(J, J_fd), c.tolerance) << c.name;
    EXPECT_GT(J.block(14, 28, 14, 8).cwiseAbs().maxCoeff(), 1e-3) << c.name;  // the controls act
    Matrix Jw(28, 36);
    task.dynamics->JacobianWrtStateControl(x, u, theta, next, Jw);
    EXPECT_EQ(Jw, J.leftCols(36)) << c.name;
  }
}

TEST(AntTangent, BadOptionsAreNamed) {
  SKIP_WITHOUT_MUJOCO();
  const Vector q_ref = tasks::AntStandingState().head(15);
  tasks::AntModelOptions o;
  o.contact_timeconst = -1.0;
  try {
    tasks::MakeAntTangentDynamics(q_ref, o);
    ADD_FAILURE() << "a negative contact time constant was accepted";
  } catch (const InvalidProblemError& e) {
    EXPECT_NE(std::string(e.what()).find("contact_timeconst"), std::string::npos) << e.what();
  }
  EXPECT_THROW(tasks::MakeAntTangentDynamics(q_ref.head(7)), InvalidProblemError);
}

// The smooth contact model (AntModelOptions::smooth_contacts, task ant_smooth).
tasks::AntModelOptions SmoothModel() { return tasks::AntSmoothContactModel(); }

// On the ground and sliding, where MuJoCo's constraints make the step's derivatives hold only
// to 1e-4 (above), the smooth model's chained transition differences agree with differences of
// the whole stage to 1e-6, and forward differences agree with central ones: a smooth step.
TEST(AntSmooth, StepIsSmoothOnTheGround) {
  SKIP_WITHOUT_MUJOCO();
  const tasks::AntTask task = tasks::MakeAntTask(SmoothModel());
  const Vector u = Vector::LinSpaced(8, -0.6, 0.6), theta = Vector::Constant(1, 2.5);
  Vector x = task.x0;
  x.segment(14, 3) << 0.3, -0.2, 0.0;  // the torso sliding: feet slip, contacts load and unload
  FiniteDifferenceOptions central, forward;
  central.scheme = FiniteDifferenceOptions::Scheme::kCentral;
  central.relative_step = 1e-6;
  central.second_order = false;
  forward = central;
  forward.scheme = FiniteDifferenceOptions::Scheme::kForward;
  forward.relative_step = 1e-8;
  Vector next(28);
  Matrix J(28, 37), J_central(28, 37), J_forward(28, 37);
  task.dynamics->Jacobian(x, u, theta, next, J);
  FiniteDifferenceDynamics(task.dynamics, central).Jacobian(x, u, theta, next, J_central);
  FiniteDifferenceDynamics(task.dynamics, forward).Jacobian(x, u, theta, next, J_forward);
  EXPECT_LT(RelativeError(J, J_central), 1e-6);
  EXPECT_LT(RelativeError(J_forward, J_central), 1e-5);
  EXPECT_GT(J.block(14, 28, 14, 8).cwiseAbs().maxCoeff(), 1e-3);  // the controls act
}

// Released in the air the ant moves as MuJoCo's own model does (no ground force, no limit
// torque mid-range); on its feet the ground holds it; a motor pressing a joint past its limit is
// held near the limit.
TEST(AntSmooth, FallsFreelyStandsAndHoldsItsJointLimits) {
  SKIP_WITHOUT_MUJOCO();
  const tasks::AntModelOptions model = SmoothModel();
  const tasks::AntTask task = tasks::MakeAntTask(model);
  tasks::AntModelOptions same_step;  // MuJoCo's contacts and limits, the smooth model's step
  same_step.timestep = model.timestep;
  same_step.frame_skip = model.frame_skip;
  const auto physical = tasks::MakeAntTangentDynamics(task.q_ref, same_step);
  const Vector zero = Vector::Zero(8), mass = Vector::Constant(1, 2.0);
  Vector air = task.x0, next(28), next_physical(28);
  air[2] = 2.0;
  task.dynamics->Evaluate(air, zero, mass, next);
  physical->Evaluate(air, zero, mass, next_physical);
  // measured 9e-9: the limit torques' softplus tails, e^{-distance/width} inside the range
  EXPECT_LT((next - next_physical).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT(next[16], -0.9 * 9.81 * model.frame_skip * model.timestep) << "falling";

  Vector x = task.x0;
  for (int k = 0; k < 20; ++k) {  // 1 s with the motors off
    task.dynamics->Evaluate(x, zero, mass, next);
    x = next;
  }
  EXPECT_GT(task.q_ref[2] + x[2], 0.1) << "the torso (radius 0.2) is held above the ground";
  EXPECT_LT(x.tail(14).norm(), 0.5) << "and comes to rest";

  // ankle 1 (tangent index 7, qpos 8) driven at full torque towards its upper limit for 1 s
  Vector drive = zero;
  drive[1] = 1.0;
  x = task.x0;
  for (int k = 0; k < 20; ++k) {
    task.dynamics->Evaluate(x, drive, mass, next);
    x = next;
  }
  const double ankle = task.q_ref[8] + x[7], upper = 60.0 * M_PI / 180.0;
  EXPECT_LT(ankle, upper + 0.1) << "held at the upper limit";
  EXPECT_GT(ankle, upper - 0.2) << "the motor drives it there";
}

// The smooth forces apply to the smooth model's own copies only: the physical model's step is
// the same before, while and after a smooth model exists.
TEST(AntSmooth, OtherModelsAreUntouched) {
  SKIP_WITHOUT_MUJOCO();
  const tasks::AntTask physical = tasks::MakeAntTask();
  const Vector u = Vector::Constant(8, 0.4), mass = Vector::Constant(1, 2.0);
  Vector before(28), during(28), after(28);
  physical.dynamics->Evaluate(physical.x0, u, mass, before);
  {
    const tasks::AntTask smooth = tasks::MakeAntTask(SmoothModel());
    Vector next(28);
    smooth.dynamics->Evaluate(smooth.x0, u, mass, next);
    physical.dynamics->Evaluate(physical.x0, u, mass, during);
  }
  physical.dynamics->Evaluate(physical.x0, u, mass, after);
  EXPECT_EQ(before, during);
  EXPECT_EQ(before, after);
}

TEST(AntSmooth, BadOptionsAreNamed) {
  SKIP_WITHOUT_MUJOCO();
  const Vector q_ref = tasks::AntStandingState().head(15);
  tasks::AntModelOptions o = SmoothModel();
  o.smooth_contact.slip_velocity = 0.0;
  try {
    tasks::MakeAntTangentDynamics(q_ref, o);
    ADD_FAILURE() << "a zero slip velocity was accepted";
  } catch (const InvalidProblemError& e) {
    EXPECT_NE(std::string(e.what()).find("slip_velocity"), std::string::npos) << e.what();
  }
  o = SmoothModel();
  o.timestep = -0.01;
  EXPECT_THROW(tasks::MakeAntTangentDynamics(q_ref, o), InvalidProblemError);
}

TEST(Ant, ShortPddpSolveReducesTheCostWithAFiniteRollout) {
  SKIP_WITHOUT_MUJOCO();
  const Problem p = tasks::MakeAnt({10});
  PddpOptions o;
  o.second_order = PddpOptions::SecondOrder::kGaussNewton;
  o.optimize_parameters = false;
  o.max_iterations = 4;
  const SolveReport r = PddpSolver(p, o).Solve();
  ASSERT_TRUE(r.usable()) << r.reason;
  EXPECT_LT(r.cost, 0.5 * r.initial_cost);
  EXPECT_TRUE(r.states.allFinite());
  EXPECT_EQ(r.derivative_source, "finite-difference");
}

// Contact-free (released 1.5 m above its standing height, 8 stages = 0.4 s of flight): the torso mass sets
// how the legs' torques move the body. On the ground this single-shooting estimator stalls
// (measured: 2.65 kg from 2.0 towards 3.0): its sensitivities chain finite differences across
// contact events through the whole window. The full-state MHE below, whose residuals span one
// step each, does recover the mass on the ground.
TEST(Ant, EstimationWindowRecoversAChangedTorsoMass) {
  SKIP_WITHOUT_MUJOCO();
  const double true_mass = 3.0;  // a 1 kg payload the model does not know about
  const tasks::AntTask task = tasks::MakeAntTask();
  const auto f = task.dynamics;
  const int H = 8;
  EstimationWindow w;
  w.name = "ant_mass";
  w.dynamics.assign(H, f);
  w.controls.resize(8, H);
  Matrix X(28, H + 1);
  X.col(0) = task.x0;
  X(2, 0) = 1.5;  // in the air
  for (int t = 0; t < H; ++t) {
    for (int i = 0; i < 8; ++i) w.controls(i, t) = 0.8 * std::sin(0.7 * t + i);
    f->Evaluate(X.col(t), w.controls.col(t), Vector::Constant(1, true_mass), X.col(t + 1));
  }
  w.measurements = X;
  w.measurement_weight = Vector::Constant(28, 10.0);
  w.process_weight = Vector::Constant(28, 1e3);
  w.arrival_state = X.col(0);
  w.arrival_weight = Vector::Constant(28, 1e3);
  w.theta_prior = Vector::Constant(1, 2.0);
  w.theta_prior_weight = Vector::Zero(1);
  w.theta_bounds = Bounds::Box(Vector::Constant(1, 0.5), Vector::Constant(1, 20.0));
  w.theta_guess = Vector::Constant(1, 2.0);
  CeresEstimatorOptions o;
  o.formulation = CeresEstimatorOptions::Formulation::kSingleShooting;
  const SolveReport r = CeresEstimator(LeastSquaresForm(w), o).Solve();
  ASSERT_TRUE(r.usable()) << r.reason;
  std::printf("ant: torso mass estimate %.6f kg (true %.1f, start 2.0), %d iterations\n", r.theta[0], true_mass,
              r.iterations);
  EXPECT_NEAR(r.theta[0], true_mass, 1e-3 * true_mass);
}

// Closed loop on the ground (ant_scenario.h, 8 steps): the two-stage controller's Ceres MHE, with
// the model's Jacobians, finds the 5 kg torso (to 1 %) from the believed 2 kg once its window has
// 4 steps, every window a true stop; the walk goes on with finite states.
TEST(Ant, ClosedLoopMheFindsThePayloadOnTheGround) {
  SKIP_WITHOUT_MUJOCO();
  AntScenarioOptions o;
  o.steps = 8;
  const ClosedLoopResult r = RunClosedLoop(MakeAntAdaptiveScenario(o), AdaptiveController::kTwoStage);
  std::printf("ant closed loop: mass estimate %.6f kg after %d steps, %d estimator failures\n",
              r.trace.back().theta_estimate[0], o.steps, r.estimator_failures);
  EXPECT_LT(r.final_theta_error, 1e-2);  // measured: 5.000000 kg after 8 steps
  EXPECT_EQ(r.estimator_failures, 0);
  for (const ClosedLoopStep& step : r.trace) {
    EXPECT_TRUE(step.x.allFinite()) << "step " << step.step;
    EXPECT_EQ(step.status.find("estimator"), std::string::npos) << "step " << step.step << ": " << step.status;
  }
}

// The seed's ant picture in its open-loop form (adaptive_mpc.h: RunOpenLoop): DDP plans the walk
// once over the whole run on the believed 2 kg torso, and the 5 kg plant running that plan ends
// short of the goal; the plan made on the true mass succeeds, the success test passing the
// oracle. (Neither plan converges: MuJoCo's contacts end both in a line-search failure, about 40
// iterations in, and the last accepted plan is run; measured: 0.36 m against 0.50 m.)
TEST(Ant, AnOpenLoopPlanOnTheBelievedMassFallsShort) {
  SKIP_WITHOUT_MUJOCO();
  const AdaptiveMpcScenario s = MakeAntAdaptiveScenario();
  const ClosedLoopResult wrong = RunOpenLoop(s, AdaptiveController::kFixedWrong, 60);
  const ClosedLoopResult oracle = RunOpenLoop(s, AdaptiveController::kOracle, 60);
  const double p_ref_x = tasks::MakeAntTask().q_ref[0];
  std::printf("ant open loop: believed mass ends at x = %.3f m (%s), true mass at x = %.3f m (%s)\n",
              p_ref_x + wrong.trace.back().x[0], wrong.trace.front().status.c_str(), p_ref_x + oracle.trace.back().x[0],
              oracle.trace.front().status.c_str());
  EXPECT_FALSE(wrong.success);
  EXPECT_TRUE(oracle.success);
  EXPECT_GT(wrong.cost, 2.0 * oracle.cost);  // measured: 26.1 against 6.59
}

}  // namespace
}  // namespace ocp
