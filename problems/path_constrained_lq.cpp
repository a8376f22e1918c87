#include "problems/path_constrained_lq.h"

#include "ocp/autodiff.h"
#include "ocp/running_cost.h"
#include "problems/quadratic_costs.h"

namespace ocp::tasks {
namespace {

struct DampedIntegrator {
  static constexpr int kNx = 2, kNu = 1, kNp = 0;
  template <class T>
  void operator()(const T* x, const T* u, const T*, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = -x[1] + u[0];
  }
};
// The integrand x1² + x2² + w u², integrated along the dynamics (running_cost.h).
struct Integrand {
  static constexpr int kNx = 2, kNu = 1, kNp = 0;
  double control_weight;
  template <class T>
  T operator()(const T* x, const T* u, const T*) const {
    return x[0] * x[0] + x[1] * x[1] + control_weight * u[0] * u[0];
  }
};
// x2 − b(t) ≤ 0 with b(t) = curvature (t − 0.5)² − offset, t fixed per stage.
struct BelowTheParabola {
  static constexpr int kNc = 1, kNx = 2, kNu = 1, kNp = 0;
  double boundary;  // b(t_k)
  template <class T>
  void operator()(const T* x, const T*, const T*, T* g) const {
    g[0] = x[1] - boundary;
  }
};

}  // namespace

Problem MakePathConstrainedLq(const TaskOptions& options) {
  const PathConstrainedLqConstants c;
  const TimeGrid grid = ResolveTimeGrid(options, c.default_horizon, 1.0);
  const auto dynamics = MakeDiscretizedDynamics(DampedIntegrator{}, options.integrator, grid.time_step);
  const auto running_cost = MakeIntegratedRunningCost(DampedIntegrator{}, Integrand{c.control_weight},
                                                      options.integrator, grid.time_step);
  ProblemDefinition def;
  def.name = "path_constrained_lq";
  for (int k = 0; k < grid.horizon; ++k) {
    const double t = k * grid.time_step;
    const double boundary = c.boundary_curvature * (t - 0.5) * (t - 0.5) - c.boundary_offset;
    def.stages.push_back({dynamics, running_cost, MakeAutoDiffPathConstraint(BelowTheParabola{boundary})});
  }
  def.terminal_cost = MakeAutoDiffTerminalCost(ZeroTerminalCost<2, 0>{});
  def.x0 = (Vector(2) << 0.0, -1.0).finished();
  def.theta.resize(0);
  def.time_step = grid.time_step;
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
