#include "problems/brachistochrone.h"

#include <cmath>

#include "ocp/autodiff.h"
#include "ocp/free_final_time.h"

namespace ocp::tasks {
namespace {

// Φ = t_f + ½ w (x - x_f)².
struct FinalTimeWithTargetPenalty {
  static constexpr int kNx = 3, kNp = 1;
  double target_x, penalty;
  template <class T>
  T operator()(const T* x, const T* p) const {
    const T miss = x[0] - target_x;
    return p[0] + 0.5 * penalty * miss * miss;
  }
};

// x(t_f) = x_f.
struct ReachesTheLine {
  static constexpr int kNc = 1, kNx = 3, kNp = 0;
  double target_x;
  template <class T>
  void operator()(const T* x, const T*, T* c) const {
    c[0] = x[0] - target_x;
  }
};

}  // namespace

double BrachistochroneConstants::OptimalFinalTime(double gravity, double target_x) {
  return std::sqrt(M_PI * target_x / gravity);
}

Problem MakeBrachistochroneConstrained(const TaskOptions& options) {
  ProblemDefinition def = MakeBrachistochrone(options).definition();
  const BrachistochroneConstants c;
  def.name = "brachistochrone_constrained";
  def.terminal_cost = MakeAutoDiffTerminalCost(FinalTimeCost<3, 1>{});
  def.terminal_constraint =
      MakeAutoDiffTerminalConstraint(TerminalConstraintOnPhysicalParameters<ReachesTheLine>{{c.target_x}});
  return Problem(std::move(def));
}

Problem MakeBrachistochrone(const TaskOptions& options) {
  const BrachistochroneConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, 1.0);  // normalised time

  ProblemDefinition def;
  def.name = "brachistochrone";
  def.state_names = {"x [ft]", "y (down) [ft]", "speed [ft/s]"};
  def.control_names = {"path angle [rad]"};
  def.parameter_names = {"final time [s]"};
  def.stages = FreeFinalTimeStages(BrachistochroneDynamics{}, options.integrator, grid.horizon);
  def.terminal_cost = MakeAutoDiffTerminalCost(FinalTimeWithTargetPenalty{c.target_x, c.penalty});
  def.x0 = Vector::Zero(3);
  def.theta = Vector::Constant(1, c.initial_final_time);
  def.theta_bounds = Bounds::Box(Vector::Constant(1, 0.05), Vector::Constant(1, 5.0));
  def.initial_controls = Matrix::Constant(1, grid.horizon, c.initial_angle);
  def.time_step = grid.time_step;  // in normalised time τ; seconds are θ · time_step
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
