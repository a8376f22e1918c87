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
  bool steady = false;  // + ½[((z − z_c)/5)² + vz² + (q/0.1)²]: hold altitude, no porpoising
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
    if (steady) {
      const T ez = (x[1] - c.cruise_altitude) / 5.0, eq = x[5] / 0.1;
      cost += 0.5 * (ez * ez + vz * vz + eq * eq);
    }
    if (cruise) {
      const T ez = (x[1] - c.cruise_altitude) / 5.0, ev = (vx - c.cruise_speed) / 2.0;
      cost += 0.5 * (ez * ez + ev * ev + vz * vz);
    }
    return cost;
  }
};

// ½ w_e [((z − z_target)/s_z)² + (vz/s_vz)² + ((vx − v_target)/s_v)² + ((x − x_target)/s_x)²]
// (the last term only if s_x > 0).
struct FlightEnd {
  static constexpr int kNx = 6, kNp = 0;
  double altitude, speed, speed_scale, weight;
  double altitude_scale = 5.0, climb_scale = 1.0;
  double position = 0.0, position_scale = 0.0;
  template <class T>
  T operator()(const T* x, const T*) const {
    const T ez = (x[1] - altitude) / altitude_scale, ev = (x[2] - speed) / speed_scale, ew = x[3] / climb_scale;
    T cost = ez * ez + ew * ew + ev * ev;
    if (position_scale > 0.0) {
      const T ex = (x[0] - position) / position_scale;
      cost += ex * ex;
    }
    return 0.5 * weight * cost;
  }
};

// z_min − z ≤ 0 and z − z_max ≤ 0: an altitude corridor.
struct AltitudeCorridor {
  static constexpr int kNc = 2, kNx = 6, kNu = 3, kNp = 0;
  double lowest, highest;
  template <class T>
  void operator()(const T* x, const T*, const T*, T* g) const {
    g[0] = lowest - x[1];
    g[1] = x[1] - highest;
  }
};

Bounds ControlBox(double lift_max, double pusher_max) {
  return Bounds::Box((Vector(3) << 0.0, 0.0, -0.5).finished(), (Vector(3) << lift_max, pusher_max, 0.5).finished());
}

// The ground (z ≥ 0) and |ϑ| ≤ 20°, a comfortable attitude for passengers.
Bounds FlightEnvelope() {
  const double inf = INFINITY, max_pitch = 20.0 * M_PI / 180.0;
  return Bounds::Box((Vector(6) << -inf, 0.0, -inf, -inf, -max_pitch, -inf).finished(),
                     (Vector(6) << inf, inf, inf, inf, max_pitch, inf).finished());
}

// What both missions share: the flight envelope, no physical parameters, durations of at least
// 1 s from the given guess, and the total time as a constraint.
void SetMissionTiming(const Vector& durations, double total_time, SwitchingTimeDefinition& d) {
  d.state_bounds = FlightEnvelope();
  d.durations = durations;
  d.physical_parameters.resize(0);
  d.min_duration = 1.0;
  d.total_time_rule = TotalTimeRule::kConstraint;
  d.total_time = total_time;
}

// Initial controls: `per_mode[i]` on every stage of mode i.
Matrix ControlsPerMode(const std::vector<int>& stages, const std::vector<Vector>& per_mode) {
  int total = 0;
  for (int n : stages) total += n;
  Matrix U(3, total);
  for (size_t i = 0, t = 0; i < stages.size(); ++i)
    for (int k = 0; k < stages[i]; ++k, ++t) U.col(static_cast<Eigen::Index>(t)) = per_mode[i];
  return U;
}

}  // namespace

double LiftCruiseAirspeed(const ConstVectorRef& x, double eps) { return std::sqrt(x[2] * x[2] + x[3] * x[3] + eps * eps); }
double LiftCruiseSinAngleOfAttack(const ConstVectorRef& x, double eps) {
  return (x[2] * std::sin(x[4]) - x[3] * std::cos(x[4])) / LiftCruiseAirspeed(x, eps);
}

SwitchingTimeDefinition MakeLiftCruiseDefinition(const TaskOptions& options) {
  const LiftCruiseConstants c;
  const TaskGrid grid = ResolveTimeGrid(options, c.default_horizon, 1.0);
  const std::vector<int> n = SplitStages(grid.horizon, 3);
  const double h = c.cruise_altitude, V = c.cruise_speed, w = 100.0;
  SwitchingTimeDefinition d;
  d.name = "lift_cruise";
  d.state_names = {"x [m]", "altitude [m]", "v_x [m/s]", "v_z [m/s]", "pitch [rad]", "pitch rate [rad/s]"};
  d.control_names = {"lift thrust [m g]", "pusher thrust [m g]", "pitch acceleration [rad/s^2]"};
  d.modes.push_back(MakeMode<3>("vertical take-off", 0, n[0], LiftCruiseDynamics{c}, FlightRunning{c, true, false, true},
                                FlightEnd{h, 0.0, 5.0, w}, options.integrator, ControlBox(1.3, 0.0)));
  d.modes.push_back(MakeMode<3>("transition", 1, n[1], LiftCruiseDynamics{c}, FlightRunning{c, true, false, false},
                                FlightEnd{h, V, 2.0, w}, options.integrator, ControlBox(1.3, 0.3)));
  d.modes.push_back(MakeMode<3>("cruise", 2, n[2], LiftCruiseDynamics{c}, FlightRunning{c, false, true, false},
                                FlightEnd{h, V, 2.0, w}, options.integrator, ControlBox(0.0, 0.3)));
  SetMissionTiming((Vector(3) << 15.0, 20.0, 25.0).finished(), c.total_time, d);
  d.x0 = Vector::Zero(6);
  d.initial_controls = ControlsPerMode(n, {(Vector(3) << 1.0, 0.0, 0.0).finished(), (Vector(3) << 1.0, 0.2, 0.0).finished(),
                                           (Vector(3) << 0.0, 0.1, 0.0).finished()});
  return d;
}

Problem MakeLiftCruise(const TaskOptions& options) { return MakeSwitchingTimeProblem(MakeLiftCruiseDefinition(options)); }

namespace {

// The landing's initial guess: one rollout, at the initial durations, of a simple flight law —
// pitch held at a target by PD on ṙ; rotor thrust that makes up the lift the slowing wing no longer
// gives ((V/V_c)² of the weight) and tracks a climb rate; in transition, pitch 11.5° (nose up:
// rotor thrust and drag slow the vehicle) until vx < 3 m/s; in hover and landing, descend at
// ≤ 2 m/s to 10 m and 0 m, and pitch against the distance to the pad.
Matrix LandingFlightLaw(const SwitchingTimeDefinition& d, const LiftCruiseConstants& c,
                        const LiftCruiseLandingConstants& l) {
  const Problem p = MakeSwitchingTimeProblem(d);
  const std::vector<int> starts = ModeStartStages(d);
  auto clamp = [](double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); };
  Matrix U(3, p.horizon());
  Vector x = d.x0, next(6);
  for (int mode = 0, t = 0; mode < 4; ++mode) {
    for (; t < starts[mode + 1]; ++t) {
      const double z = x[1], vx = x[2], vz = x[3], pitch = x[4], q = x[5];
      const double V = LiftCruiseAirspeed(x, c.smoothing_speed);
      auto pitch_rate_for = [&](double target) { return clamp(-0.5 * (pitch - target) - q, -0.5, 0.5); };
      auto lift_for = [&](double climb, double wing) {
        return clamp((1.0 + 0.3 * (climb - vz)) / std::cos(pitch) - wing, 0.0, 1.3);
      };
      if (mode == 0) {
        U.col(t) << 0.0, 0.1, pitch_rate_for(d.x0[4]);
      } else if (mode == 1) {
        const double wing = (V / c.cruise_speed) * (V / c.cruise_speed);
        U.col(t) << lift_for(0.2 * (c.cruise_altitude - z), wing), 0.0, pitch_rate_for(vx > 3.0 ? 0.2 : 0.0);
      } else {
        const double target_altitude = mode == 2 ? l.hover_altitude : 0.0;
        const double pad_pitch = clamp(0.01 * (x[0] - l.pad_position) + 0.1 * vx, -0.2, 0.2);
        U.col(t) << lift_for(clamp(0.3 * (target_altitude - z), -2.0, 2.0), 0.0), 0.0, pitch_rate_for(pad_pitch);
      }
      p.dynamics(t).Evaluate(x, U.col(t), p.nominal_theta(), next);
      x = next;
    }
  }
  return U;
}

}  // namespace

Vector LiftCruiseTrimmedCruiseState(const LiftCruiseConstants& c) {
  // Level flight at V_c: lift = weight, so C_L = 2 m g / (ρ S V²) and sin α = (C_L − C_L0)/C_Lα,
  // with the pitch equal to α (zero flight-path angle).
  const double V = c.cruise_speed;
  const double lift_coefficient = 2.0 * c.mass * c.gravity / (c.air_density * c.wing_area * V * V);
  const double alpha = std::asin((lift_coefficient - c.lift_at_zero) / c.lift_slope);
  return (Vector(6) << 0.0, c.cruise_altitude, V, 0.0, alpha, 0.0).finished();
}

SwitchingTimeDefinition MakeLiftCruiseLandingDefinition(const TaskOptions& options) {
  const LiftCruiseConstants c;
  const LiftCruiseLandingConstants l;
  const TaskGrid grid = ResolveTimeGrid(options, l.default_horizon, 1.0);
  const std::vector<int> n = SplitStages(grid.horizon, 4);
  const double h = c.cruise_altitude, V = c.cruise_speed, w = 100.0;
  SwitchingTimeDefinition d;
  d.name = "lift_cruise_landing";
  d.state_names = {"x [m]", "altitude [m]", "v_x [m/s]", "v_z [m/s]", "pitch [rad]", "pitch rate [rad/s]"};
  d.control_names = {"lift thrust [m g]", "pusher thrust [m g]", "pitch acceleration [rad/s^2]"};
  const AltitudeCorridor corridor{l.corridor_lowest, l.corridor_highest};
  d.modes.push_back(WithPathConstraint<4>(
      MakeMode<4>("cruise", 0, n[0], LiftCruiseDynamics{c}, FlightRunning{c, false, true, false},
                  FlightEnd{h, V, 2.0, w}, options.integrator, ControlBox(0.0, 0.3)),
      corridor));
  d.modes.push_back(WithPathConstraint<4>(
      MakeMode<4>("transition", 1, n[1], LiftCruiseDynamics{c}, FlightRunning{c, true, false, false, true},
                  FlightEnd{h, 0.0, 1.0, w}, options.integrator, ControlBox(1.3, 0.3)),
      corridor));
  d.modes.push_back(MakeMode<4>("hover", 2, n[2], LiftCruiseDynamics{c}, FlightRunning{c, true, false, true},
                                FlightEnd{l.hover_altitude, 0.0, 0.5, w, 2.0, 0.5, l.pad_position, 1.0},
                                options.integrator, ControlBox(1.3, 0.0)));
  d.modes.push_back(MakeMode<4>("vertical landing", 3, n[3], LiftCruiseDynamics{c},
                                FlightRunning{c, true, false, true},
                                FlightEnd{0.0, 0.0, 0.5, w, 0.2, l.touchdown_speed, l.pad_position, 1.0},
                                options.integrator, ControlBox(1.3, 0.0)));
  SetMissionTiming(l.initial_durations, l.total_time, d);
  d.x0 = LiftCruiseTrimmedCruiseState(c);
  d.state_bounds.lower[3] = -l.max_climb_rate;
  d.state_bounds.upper[3] = l.max_climb_rate;
  d.initial_controls = LandingFlightLaw(d, c, l);
  return d;
}

Problem MakeLiftCruiseLanding(const TaskOptions& options) {
  return MakeSwitchingTimeProblem(MakeLiftCruiseLandingDefinition(options));
}

}  // namespace ocp::tasks
