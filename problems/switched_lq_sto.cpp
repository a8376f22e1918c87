#include "problems/switched_lq_sto.h"

namespace ocp::tasks {
namespace {

struct LinearMode {
  static constexpr int kNx = 2, kNu = 1, kNp = 0;
  double a11, a12, a21, a22, b1, b2;
  template <class T>
  void operator()(const T* x, const T* u, const T*, T* xdot) const {
    xdot[0] = a11 * x[0] + a12 * x[1] + b1 * u[0];
    xdot[1] = a21 * x[0] + a22 * x[1] + b2 * u[0];
  }
};
struct TrackingEffort {
  static constexpr int kNx = 2, kNu = 1, kNp = 0;
  template <class T>
  T operator()(const T* x, const T* u, const T*) const {
    const T e = x[1] - 2.0;
    return 0.5 * (e * e + u[0] * u[0]);
  }
};
struct NoEndCost {
  static constexpr int kNx = 2, kNp = 0;
  template <class T>
  T operator()(const T*, const T*) const {
    return T(0.0);
  }
};
struct FinalTarget {
  static constexpr int kNx = 2, kNp = 0;
  template <class T>
  T operator()(const T* x, const T*) const {
    const T e1 = x[0] - 4.0, e2 = x[1] - 2.0;
    return 0.5 * (e1 * e1 + e2 * e2);
  }
};

}  // namespace

std::vector<int> SplitStages(int horizon, int modes) {
  if (horizon < modes) throw InvalidProblemError("horizon", "needs at least one stage per mode");
  std::vector<int> stages(modes, horizon / modes);
  for (int i = 0; i < horizon % modes; ++i) ++stages[modes - 1 - i];
  return stages;
}

SwitchingTimeDefinition MakeSwitchedLqStoDefinition(const TaskOptions& options) {
  const TaskGrid grid = ResolveTimeGrid(options, 200, 1.0);
  const std::vector<int> n = SplitStages(grid.horizon, 2);
  SwitchingTimeDefinition d;
  d.name = "switched_lq_sto";
  d.state_names = {"x1 [-]", "x2 [-]"};
  d.control_names = {"u [-]"};
  d.modes.push_back(MakeMode<2>("mode 1", 0, n[0], LinearMode{0.6, 1.2, -0.8, 3.4, 1.0, 1.0}, TrackingEffort{},
                                NoEndCost{}, options.integrator));
  d.modes.push_back(MakeMode<2>("mode 2", 1, n[1], LinearMode{4.0, 3.0, -1.0, 0.0, 2.0, -1.0}, TrackingEffort{},
                                FinalTarget{}, options.integrator));
  d.x0 = (Vector(2) << 0.0, 2.0).finished();
  d.durations = (Vector(2) << 1.0, 1.0).finished();
  d.physical_parameters.resize(0);
  d.min_duration = 0.01;
  d.total_time_rule = TotalTimeRule::kConstraint;
  d.total_time = 2.0;
  return d;
}

Problem MakeSwitchedLqSto(const TaskOptions& options) { return MakeSwitchingTimeProblem(MakeSwitchedLqStoDefinition(options)); }

}  // namespace ocp::tasks
