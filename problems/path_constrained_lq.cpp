#include "problems/path_constrained_lq.h"

#include "ocp/autodiff.h"
#include "ocp/time_varying.h"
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
// x2 − b(t) ≤ 0 with b(t) = curvature (t − 0.5)² − offset (time_varying.h imposes it at each t_k).
struct BelowTheParabola {
  static constexpr int kNc = 1, kNx = 2, kNu = 1, kNp = 0;
  double curvature, offset;
  template <class T>
  void operator()(double t, const T* x, const T*, const T*, T* g) const {
    g[0] = x[1] - (curvature * (t - 0.5) * (t - 0.5) - offset);
  }
};

}  // namespace

Problem MakePathConstrainedLq(const TaskOptions& options) {
  const PathConstrainedLqConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, 1.0);
  ProblemDefinition def;
  def.name = "path_constrained_lq";
  def.state_names = {"x1 [-]", "x2 [-]"};
  def.control_names = {"u [-]"};
  def.stages = StagesOnGrid(DampedIntegrator{}, Integrand{c.control_weight},
                            BelowTheParabola{c.boundary_curvature, c.boundary_offset}, options.integrator,
                            MakeTimeGrid(grid.horizon, 1.0));
  def.terminal_cost = MakeAutoDiffTerminalCost(ZeroTerminalCost<2, 0>{});
  def.x0 = (Vector(2) << 0.0, -1.0).finished();
  def.theta.resize(0);
  def.time_step = grid.time_step;
  return Problem(std::move(def));
}

}  // namespace ocp::tasks
