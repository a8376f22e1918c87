// The fixed-size backward pass (backward_pass_fixed.h) computes what the dynamic-size steps
// compute: gains, the parameter step and the expected reduction, on every built-in task that
// has an instantiation, θ fixed and optimised, Gauss-Newton and full second order, along a
// rollout where control bounds are active at some stages (so both its branches run).
#include <gtest/gtest.h>

#include "ddp/backward_pass_fixed.h"
#include "ocp/shooting_form.h"
#include "problems/registry.h"

namespace ocp {
namespace {

double RelativeGap(const Matrix& a, const Matrix& b) {
  if (a.size() == 0) return 0.0;
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

struct Pass {
  Pass(const Problem& p, int npo, bool second_order, bool fixed, double control_scale, bool theta_curvature = false)
      : w(p, npo, second_order) {
    w.fixed_size_kernels = fixed;
    w.theta_curvature = theta_curvature;
    w.theta = p.nominal_theta();
    w.U = control_scale * p.initial_controls();
    if (!w.U.allFinite() || w.U.cwiseAbs().maxCoeff() == 0.0) w.U.setConstant(control_scale);
    for (int t = 0; t < p.horizon(); ++t) w.U.col(t) = w.U.col(t).cwiseMax(p.control_bounds(t).lower).cwiseMin(p.control_bounds(t).upper);
    ShootingForm(p).Rollout(w.U, w.theta, w.X);
    pddp::EvaluateDerivatives(p, w);
  }
  pddp::Workspace w;
};

TEST(FixedSizeBackwardPass, MatchesTheDynamicStepsOnEveryInstantiatedTask) {
  // μ = 0.1 keeps every Q_uu well conditioned, so the gaps (1e-9 of each quantity's size) measure
  // the code rather than round-off grown through an ill-conditioned recursion: at μ = 1e-3 the
  // brachistochrone's Gauss-Newton pass differs by 2e-8 between the two summation orders, and at
  // μ = 0.1 by 1e-10, growing stage by stage from the end; every other task agrees to 1e-12.
  constexpr double kMu = 0.1;
  int compared = 0;
  for (const auto& task : tasks::AllTasks()) {
    const Problem p = task.make({});
    for (int npo : {0, p.np()}) {
      // Gauss-Newton, Gauss-Newton with the θ columns of V'_x·F_zz (theta_curvature), full.
      for (int mode : {0, 1, 2}) {
        const bool second_order = mode == 2, theta_curvature = mode == 1;
        if (theta_curvature && npo == 0) continue;
        for (double scale : {1.0, 3.0}) {  // ×3 pushes some controls onto their bounds
          SCOPED_TRACE(task.name + " npo " + std::to_string(npo) + (mode == 2 ? " full" : mode == 1 ? " gn+theta" : " gn") +
                       " scale " + std::to_string(scale));
          Pass fixed(p, npo, second_order, true, scale, theta_curvature),
              dynamic(p, npo, second_order, false, scale, theta_curvature);
          if (!fixed.w.X.allFinite()) continue;
          bool completed = false;
          if (!pddp::FixedSizeBackwardPass(p, kMu, fixed.w, &completed)) break;  // no instantiation
          const bool dynamic_completed = pddp::BackwardPass(p, kMu, dynamic.w);
          ASSERT_EQ(completed, dynamic_completed);
          if (!completed) continue;
          ++compared;
          for (int t = 0; t < p.horizon(); ++t) {
            EXPECT_LE(RelativeGap(fixed.w.k[t], dynamic.w.k[t]), 1e-9) << "k at stage " << t;
            ASSERT_LE(RelativeGap(fixed.w.K[t], dynamic.w.K[t]), 1e-9) << "K at stage " << t;
            ASSERT_LE(RelativeGap(fixed.w.M[t], dynamic.w.M[t]), 1e-9) << "M at stage " << t;
          }
          EXPECT_LE(RelativeGap(fixed.w.m, dynamic.w.m), 1e-9);
          // The expected decrease sums terms of both signs: with theta_curvature the brachistochrone's
          // at scale 3 (−5.2e6) differs by 1.4e-9 between the two summation orders (measured).
          const double sums = theta_curvature ? 1e-8 : 1e-9;
          EXPECT_NEAR(fixed.w.expected_linear, dynamic.w.expected_linear,
                      sums * std::max(1.0, std::abs(dynamic.w.expected_linear)));
          EXPECT_NEAR(fixed.w.expected_quadratic, dynamic.w.expected_quadratic,
                      sums * std::max(1.0, std::abs(dynamic.w.expected_quadratic)));
          EXPECT_LE(RelativeGap(fixed.w.Vyy, dynamic.w.Vyy), 1e-9);
        }
      }
    }
  }
  EXPECT_GE(compared, 60) << "too few backward passes compared: an instantiation or a task went missing";
}

TEST(ThetaCurvature, IsTheFullPassWhereOnlyTheParametersCurveTheDynamics) {
  // The LQR's x⁺ = A x + B u / m is linear in (x, u) for a given mass θ = m: all of V'_x·F_zz
  // lies in its θ columns and rows, so the Gauss-Newton pass with theta_curvature is the full
  // second-order one; without them it is not (the test can tell the two apart).
  const Problem p = tasks::FindTask("lqr").make({});
  ASSERT_GT(p.np(), 0);
  for (bool fixed_size : {true, false}) {
    SCOPED_TRACE(fixed_size ? "fixed-size" : "dynamic");
    Pass full(p, p.np(), true, fixed_size, 1.0), theta(p, p.np(), false, fixed_size, 1.0, true),
        plain(p, p.np(), false, fixed_size, 1.0);
    constexpr double kMu = 0.1;
    ASSERT_TRUE(pddp::BackwardPass(p, kMu, full.w));
    ASSERT_TRUE(pddp::BackwardPass(p, kMu, theta.w));
    ASSERT_TRUE(pddp::BackwardPass(p, kMu, plain.w));
    double plain_gap = 0.0;
    for (int t = 0; t < p.horizon(); ++t) {
      EXPECT_LE(RelativeGap(theta.w.k[t], full.w.k[t]), 1e-12) << "k at stage " << t;
      EXPECT_LE(RelativeGap(theta.w.K[t], full.w.K[t]), 1e-12) << "K at stage " << t;
      EXPECT_LE(RelativeGap(theta.w.M[t], full.w.M[t]), 1e-12) << "M at stage " << t;
      plain_gap = std::max(plain_gap, RelativeGap(plain.w.M[t], full.w.M[t]));
    }
    EXPECT_LE(RelativeGap(theta.w.m, full.w.m), 1e-12);
    EXPECT_NEAR(theta.w.expected_quadratic, full.w.expected_quadratic, 1e-12 * std::abs(full.w.expected_quadratic));
    EXPECT_GT(plain_gap, 1e-3) << "the Gauss-Newton pass should differ from the full one in M";
  }
}

TEST(FixedSizeBackwardPass, ReducedGradientsMatchTheDynamicSteps) {
  // Both of ReducedGradient's gradients, open loop and in the gains' coordinates, after a backward
  // pass (nonzero gains) along a rollout, with controls on their bounds at some stages.
  int compared = 0, changed = 0;
  for (const auto& task : tasks::AllTasks()) {
    const Problem p = task.make({});
    for (int npo : {0, p.np()}) {
      for (double scale : {1.0, 3.0}) {
        SCOPED_TRACE(task.name + " npo " + std::to_string(npo) + " scale " + std::to_string(scale));
        Pass fixed(p, npo, false, true, scale), dynamic(p, npo, false, false, scale);
        if (!fixed.w.X.allFinite()) continue;
        bool completed = false;
        if (!pddp::FixedSizeBackwardPass(p, 0.1, fixed.w, &completed)) break;  // no instantiation
        if (!completed) continue;
        dynamic.w.K = fixed.w.K;
        dynamic.w.M = fixed.w.M;
        ASSERT_TRUE(pddp::FixedSizeReducedGradient(p, fixed.w));
        pddp::ReducedGradient(p, dynamic.w);
        ++compared;
        EXPECT_LE(RelativeGap(fixed.w.grad_U, dynamic.w.grad_U), 1e-12);
        EXPECT_LE(RelativeGap(fixed.w.grad_theta, dynamic.w.grad_theta), 1e-12);
        EXPECT_LE(RelativeGap(fixed.w.policy_grad_U, dynamic.w.policy_grad_U), 1e-12);
        EXPECT_LE(RelativeGap(fixed.w.policy_grad_theta, dynamic.w.policy_grad_theta), 1e-12);
        if (RelativeGap(fixed.w.policy_grad_U, fixed.w.grad_U) > 1e-6) ++changed;  // (all controls held: equal)
      }
    }
  }
  EXPECT_GE(compared, 40) << "too few gradients compared: an instantiation or a task went missing";
  EXPECT_GE(changed, 10) << "the gains change the gradient's coordinates where controls are free";
}

}  // namespace
}  // namespace ocp
