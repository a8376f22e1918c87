#include "problems/lift_cruise.h"

#include <cmath>

#include "problems/switched_lq_sto.h"

namespace ocp::tasks {
namespace {

struct LiftCruiseDynamics {
  static constexpr int kNx = 6, kNu = 3, kNp = 0;
  LiftCruiseConstants c;
  template <class T>
  void operator()(const T* x, const T* u, const T*, T* xdot) const {
    using std::cos;
    using std::sin;
    using std::sqrt;
    const T &vx = x[2], &vz = x[3], &pitch = x[4];
    const T sp = sin(pitch), cp = cos(pitch);
    const T V = sqrt(vx * vx + vz * vz + c.smoothing_speed * c.smoothing_speed);
    const T sin_alpha = (vx * sp - vz * cp) / V;
    const T CL = c.lift_at_zero + c.lift_slope * sin_alpha;
    const T CD = c.drag_at_zero + c.induced_drag * CL * CL;
    const T aero = 0.5 * c.air_density * c.wing_area * V / c.mass;  // per unit mass
    xdot[0] = vx;
    xdot[1] = vz;
    xdot[2] = c.gravity * (u[1] * cp - u[0] * sp) + aero * (-CL * vz - CD * vx);
    xdot[3] = c.gravity * (u[1] * sp + u[0] * cp) - c.gravity + aero * (CL * vx - CD * vz);
    xdot[4] = x[5];
    xdot[5] = u[2];
  }
};

// Effort, pitch, the α penalty, and (take-off, transition) 1 per second, (cruise) tracking.
struct FlightRunning {
  static constexpr int kNx = 6, kNu = 3, kNp = 0;
  LiftCruiseConstants c;
  bool timed, cruise, vertical;
  template <class T>
  T operator()(const T* x, const T* u, const T*) const {
    using std::sin;
    using std::cos;
    using std::sqrt;
    const T &vx = x[2], &vz = x[3], &pitch = x[4];
    const T V2 = vx * vx + vz * vz + c.smoothing_speed * c.smoothing_speed;
    const T sin_alpha = (vx * sin(pitch) - vz * cos(pitch)) / sqrt(V2);
    const double limit = std::sin(c.max_angle_of_attack);
    // max(0, |s| − limit)² written smoothly enough for second derivatives: both sides separately.
    const T over = sin_alpha - limit, under = -sin_alpha - limit;
    const T excess = (over > 0.0 ? over * over : T(0.0)) + (under > 0.0 ? under * under : T(0.0));
    T cost = 0.5 * (u[0] * u[0] + 10.0 * u[1] * u[1] + u[2] * u[2] + pitch * pitch) +
             1e4 * (V2 * V2) / std::pow(c.cruise_speed, 4) * excess;
    if (timed) cost += 1.0;
    if (vertical) cost += 0.5 * vx * vx;  // vertical take-off: no horizontal speed
    if (cruise) {
      const T ez = (x[1] - c.cruise_altitude) / 5.0, ev = (vx - c.cruise_speed) / 2.0;
      cost += 0.5 * (ez * ez + ev * ev + vz * vz);
    }
    return cost;
  }
};

// ½ w_e [((z − 30)/5)² + (vz/1)² + ((vx − v_target)/s_v)²].
struct FlightEnd {
  static constexpr int kNx = 6, kNp = 0;
  double altitude, speed, speed_scale, weight;
  template <class T>
  T operator()(const T* x, const T*) const {
    const T ez = (x[1] - altitude) / 5.0, ev = (x[2] - speed) / speed_scale;
    return 0.5 * weight * (ez * ez + x[3] * x[3] + ev * ev);
  }
};

Bounds ControlBox(double lift_max, double pusher_max) {
  return Bounds::Box((Vector(3) << 0.0, 0.0, -0.5).finished(), (Vector(3) << lift_max, pusher_max, 0.5).finished());
}

}  // namespace

double LiftCruiseAirspeed(const ConstVectorRef& x, double eps) { return std::sqrt(x[2] * x[2] + x[3] * x[3] + eps * eps); }
double LiftCruiseSinAngleOfAttack(const ConstVectorRef& x, double eps) {
  return (x[2] * std::sin(x[4]) - x[3] * std::cos(x[4])) / LiftCruiseAirspeed(x, eps);
}

SwitchingTimeDefinition MakeLiftCruiseDefinition(const TaskOptions& options) {
  const LiftCruiseConstants c;
  const TimeGrid grid = ResolveTimeGrid(options, c.default_horizon, 1.0);
  const std::vector<int> n = SplitStages(grid.horizon, 3);
  const double h = c.cruise_altitude, V = c.cruise_speed, w = 100.0;
  SwitchingTimeDefinition d;
  d.name = "lift_cruise";
  d.modes.push_back(MakeMode<3>("vertical take-off", 0, n[0], LiftCruiseDynamics{c}, FlightRunning{c, true, false, true},
                                FlightEnd{h, 0.0, 5.0, w}, options.integrator, ControlBox(1.3, 0.0)));
  d.modes.push_back(MakeMode<3>("transition", 1, n[1], LiftCruiseDynamics{c}, FlightRunning{c, true, false, false},
                                FlightEnd{h, V, 2.0, w}, options.integrator, ControlBox(1.3, 0.3)));
  d.modes.push_back(MakeMode<3>("cruise", 2, n[2], LiftCruiseDynamics{c}, FlightRunning{c, false, true, false},
                                FlightEnd{h, V, 2.0, w}, options.integrator, ControlBox(0.0, 0.3)));
  d.x0 = Vector::Zero(6);
  // The ground (z ≥ 0) and |ϑ| ≤ 20°, a comfortable attitude for passengers.
  const double inf = INFINITY, max_pitch = 20.0 * M_PI / 180.0;
  d.state_bounds = Bounds::Box((Vector(6) << -inf, 0.0, -inf, -inf, -max_pitch, -inf).finished(),
                               (Vector(6) << inf, inf, inf, inf, max_pitch, inf).finished());
  d.durations = (Vector(3) << 15.0, 20.0, 25.0).finished();
  d.physical_parameters.resize(0);
  d.min_duration = 1.0;
  d.total_time_rule = TotalTimeRule::kConstraint;
  d.total_time = c.total_time;
  d.initial_controls = Matrix::Zero(3, grid.horizon);
  for (int t = 0; t < grid.horizon; ++t) {
    if (t < n[0]) d.initial_controls.col(t) << 1.0, 0.0, 0.0;
    else if (t < n[0] + n[1]) d.initial_controls.col(t) << 1.0, 0.2, 0.0;
    else d.initial_controls.col(t) << 0.0, 0.1, 0.0;
  }
  return d;
}

Problem MakeLiftCruise(const TaskOptions& options) { return MakeSwitchingTimeProblem(MakeLiftCruiseDefinition(options)); }

}  // namespace ocp::tasks
