// Convergence studies (bench/cli/convergence_study.h): the order and Richardson columns recover
// a known power law exactly, refuse grids they cannot judge, and on published problems the
// extrapolated optimum meets the published continuous value far closer than any one grid does.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "cli/benchmark_plan.h"
#include "cli/convergence_study.h"
#include "problems/brachistochrone.h"
#include "problems/steering.h"
#include "problems/quadratic_costs.h"
#include "ocp/running_cost.h"

namespace ocp::bench {
namespace {

std::vector<double> PowerLaw(const std::vector<int>& horizons, double limit, double constant, double order) {
  std::vector<double> costs;
  for (int T : horizons) costs.push_back(limit + constant * std::pow(1.0 / T, order));
  return costs;
}

TEST(ConvergenceStudy, RecoversTheOrderAndLimitOfAPowerLaw) {
  const std::vector<int> doubling = {10, 20, 40, 80};
  const auto rows = ConvergenceColumns(doubling, PowerLaw(doubling, 1.5, 0.3, 2.0), 1.5);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_TRUE(std::isnan(rows[0].difference));
  EXPECT_TRUE(std::isnan(rows[1].observed_order));
  for (int k = 2; k < 4; ++k) {
    EXPECT_NEAR(rows[k].observed_order, 2.0, 1e-9);
    EXPECT_NEAR(rows[k].extrapolated, 1.5, 1e-12);
    EXPECT_NEAR(rows[k].reference_error, 0.3 / (doubling[k] * doubling[k]), 1e-15);
    EXPECT_EQ(rows[k].note, "");
  }
  const std::vector<int> tripling = {10, 30, 90};  // any constant factor, any order
  const auto first_order = ConvergenceColumns(tripling, PowerLaw(tripling, -2.0, 5.0, 1.0));
  EXPECT_NEAR(first_order[2].observed_order, 1.0, 1e-9);
  EXPECT_NEAR(first_order[2].extrapolated, -2.0, 1e-12);
  EXPECT_TRUE(std::isnan(first_order[2].reference_error));  // no reference
}

TEST(ConvergenceStudy, SaysWhereNoOrderCanBeEstimated) {
  const std::vector<int> horizons = {10, 20, 40, 80};
  const auto oscillating = ConvergenceColumns(horizons, {1.0, 0.9, 0.95, 0.96});
  EXPECT_TRUE(std::isnan(oscillating[2].observed_order));
  EXPECT_NE(oscillating[2].note.find("change sign"), std::string::npos);
  EXPECT_NEAR(oscillating[3].observed_order, std::log2(0.05 / 0.01), 1e-12);  // same sign again
  const auto exact = ConvergenceColumns(horizons, {2.0, 2.0, 2.0, 2.0});
  EXPECT_TRUE(std::isnan(exact[3].extrapolated));
  EXPECT_NE(exact[3].note.find("no change"), std::string::npos);
  const auto growing = ConvergenceColumns(horizons, {1.0, 1.1, 1.3, 1.7});
  EXPECT_TRUE(std::isnan(growing[3].extrapolated));
  EXPECT_TRUE(std::isnan(growing[3].observed_order));  // not a (negative) order
  EXPECT_NE(growing[3].note.find("do not shrink"), std::string::npos);
  const auto broken = ConvergenceColumns(horizons, {1.0, 1.1, NAN, 1.2});
  EXPECT_NE(broken[2].note.find("not finite"), std::string::npos);
}

std::string ErrorOf(const std::vector<int>& horizons) {
  try {
    ConvergenceColumns(horizons, std::vector<double>(horizons.size(), 1.0));
  } catch (const PlanError& e) {
    return e.what();
  }
  return "";
}

TEST(ConvergenceStudy, RefusesGridsWithoutOneRefinementFactor) {
  EXPECT_NE(ErrorOf({50}).find("at least 2 horizons"), std::string::npos);
  EXPECT_NE(ErrorOf({50, 25}).find("must increase"), std::string::npos);
  EXPECT_NE(ErrorOf({0, 10}).find("not a positive horizon"), std::string::npos);
  EXPECT_NE(ErrorOf({25, 50, 75}).find("one constant factor"), std::string::npos);
  EXPECT_EQ(ErrorOf({40, 60, 90}), "");  // factor 3/2, exact in integers
}

// COPS' steering problem and the analytic brachistochrone: piecewise-constant controls make the
// discrete optimum second order in Δt; extrapolated, three grids meet the continuous value to
// about 1e-9, where the finest grid alone is 1e-6 off.
TEST(ConvergenceStudy, ExtrapolationMeetsPublishedContinuousOptima) {
  struct Case {
    std::string task;
    double published;
  };
  for (const Case& c : {Case{"steering", tasks::SteeringConstants{}.reference_final_time},
                        Case{"brachistochrone_constrained", tasks::BrachistochroneConstants::OptimalFinalTime()}}) {
    const ConvergenceStudy study = StudyConvergence(c.task, "ipopt", {50, 100, 200}, {}, Integrator::kRK4);
    ASSERT_EQ(study.rows.size(), 3u);
    EXPECT_EQ(study.reference.cost, c.published) << c.task;
    for (const ConvergenceRow& row : study.rows) EXPECT_EQ(row.status, SolveStatus::kConverged) << c.task;
    const ConvergenceRow& finest = study.rows.back();
    EXPECT_NEAR(finest.observed_order, 2.0, 0.05) << c.task;
    EXPECT_GT(std::abs(finest.reference_error), 3e-7) << c.task;
    EXPECT_NEAR(finest.extrapolated, c.published, 1e-8) << c.task << "\n" << study.Text();
  }
}

// ẋ = −θ x + u with u pinned to 0 and J(θ) = ∫_0^1 (x − ½)² dt + ½·10⁻²(θ − 1)²: θ alone is
// optimised, so no control is discretised and the optimum converges at RK4's own order, h⁴.
struct Decay {
  static constexpr int kNx = 1, kNu = 1, kNp = 1;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    xdot[0] = -p[0] * x[0] + u[0];
  }
};
struct DistanceFromHalf {
  static constexpr int kNx = 1, kNu = 1, kNp = 1;
  template <class T>
  T operator()(const T* x, const T*, const T*) const {
    return (x[0] - 0.5) * (x[0] - 0.5);
  }
};
struct ThetaPrior {
  static constexpr int kNx = 1, kNp = 1;
  template <class T>
  T operator()(const T*, const T* p) const {
    return 0.005 * (p[0] - 1.0) * (p[0] - 1.0);
  }
};
Problem DecayFit(int T) {
  const double dt = 1.0 / T;
  const auto dynamics = MakeDiscretizedDynamics(Decay{}, Integrator::kRK4, dt);
  const auto cost = MakeIntegratedRunningCost(Decay{}, DistanceFromHalf{}, Integrator::kRK4, dt);
  ProblemDefinition def;
  def.name = "decay_fit";
  for (int t = 0; t < T; ++t) def.stages.push_back({dynamics, cost});
  def.terminal_cost = MakeAutoDiffTerminalCost(ThetaPrior{});
  def.x0 = Vector::Constant(1, 1.0);
  def.theta = Vector::Constant(1, 1.0);
  def.control_bounds = Bounds::Box(Vector::Zero(1), Vector::Zero(1));
  def.time_step = dt;
  return Problem(std::move(def));
}

TEST(ConvergenceStudy, ASmoothParameterProblemConvergesAtTheIntegratorsOrder) {
  for (const std::string solver : {"pddp", "ipopt"}) {
    const ConvergenceStudy study = StudyConvergence(DecayFit, {}, solver, {4, 8, 16, 32}, {});
    for (const ConvergenceRow& row : study.rows) EXPECT_EQ(row.status, SolveStatus::kConverged) << solver;
    for (int k = 2; k < 4; ++k) EXPECT_NEAR(study.rows[k].observed_order, 4.0, 0.2) << solver << "\n" << study.Text();
    // The finest grid's estimated error is its true one to 5 % (against 256 stages, 4096 times closer).
    const double fine = RunSolver(solver, DecayFit(256), {}).cost;
    const ConvergenceRow& finest = study.rows.back();
    EXPECT_NEAR(std::abs(finest.cost - fine), finest.estimated_error, 0.05 * finest.estimated_error) << solver;
    EXPECT_LT(std::abs(finest.extrapolated - fine), 0.05 * finest.estimated_error) << solver;
  }
}

TEST(ConvergenceStudy, CsvHasOneFieldPerColumn) {
  ConvergenceStudy study;
  study.task = "steering";
  study.solver = "ipopt";
  study.rows = ConvergenceColumns({10, 20, 40}, {1.0, 0.9, 0.95});
  study.rows[2].note = "a note, with a comma";
  std::istringstream csv(study.Csv());
  std::string header, line;
  std::getline(csv, header);
  const auto columns = std::count(header.begin(), header.end(), ',');
  int lines = 0;
  while (std::getline(csv, line)) {
    ++lines;
    // Commas inside the quoted note do not count.
    int fields = 0;
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"') quoted = !quoted;
      if (ch == ',' && !quoted) ++fields;
    }
    EXPECT_EQ(fields, columns) << line;
  }
  EXPECT_EQ(lines, 3);
}

}  // namespace
}  // namespace ocp::bench
