#include "ocp/problem.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace ocp {
namespace {

std::string Indexed(const std::string& field, int i) { return field + "[" + std::to_string(i) + "]"; }

std::string Str(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void CheckSize(const std::string& field, Eigen::Index size, int expected, const std::string& what) {
  if (size != expected) {
    throw InvalidProblemError(field, "size " + std::to_string(size) + " does not match " + what +
                                         " = " + std::to_string(expected));
  }
}

void CheckFinite(const std::string& field, const Vector& v) {
  for (int i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) throw InvalidProblemError(Indexed(field, i), "is not finite (" + Str(v[i]) + ")");
  }
}

// Fills an empty Bounds with ±inf and checks a given one (ValidateBounds).
void NormalizeBounds(const std::string& field, int n, Bounds& b) {
  if (b.lower.size() == 0 && b.upper.size() == 0) {
    b = Bounds::Unbounded(n);
    return;
  }
  ValidateBounds(field, n, b);
}

}  // namespace

void ValidateBounds(const std::string& field, int n, const Bounds& b) {
  CheckSize(field + ".lower", b.lower.size(), n, "its dimension");
  CheckSize(field + ".upper", b.upper.size(), n, "its dimension");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    if (std::isnan(b.lower[i])) throw InvalidProblemError(Indexed(field + ".lower", i), "is NaN");
    if (std::isnan(b.upper[i])) throw InvalidProblemError(Indexed(field + ".upper", i), "is NaN");
    if (b.lower[i] == kInf) throw InvalidProblemError(Indexed(field + ".lower", i), "is +inf: no value satisfies it");
    if (b.upper[i] == -kInf) throw InvalidProblemError(Indexed(field + ".upper", i), "is -inf: no value satisfies it");
    if (b.lower[i] > b.upper[i]) {
      throw InvalidProblemError(Indexed(field, i), "lower bound " + Str(b.lower[i]) +
                                                       " exceeds upper bound " + Str(b.upper[i]));
    }
  }
}

Bounds Bounds::Unbounded(int n) {
  const double inf = std::numeric_limits<double>::infinity();
  return Bounds{Vector::Constant(n, -inf), Vector::Constant(n, inf)};
}

bool Bounds::IsBounded() const {
  return (lower.array() > -std::numeric_limits<double>::infinity()).any() ||
         (upper.array() < std::numeric_limits<double>::infinity()).any();
}

double Bounds::Violation(const ConstVectorRef& v) const {
  double worst = 0.0;
  for (int i = 0; i < v.size(); ++i) worst = std::max({worst, lower[i] - v[i], v[i] - upper[i]});
  return worst;
}

Problem::Problem(ProblemDefinition definition) : def_(std::move(definition)) {
  const int horizon = static_cast<int>(def_.stages.size());
  if (horizon == 0) throw InvalidProblemError("stages", "horizon T = 0: a problem needs at least one stage");
  if (!def_.stages[0].dynamics) throw InvalidProblemError("stages[0].dynamics", "is null");
  nx_ = def_.stages[0].dynamics->nx();
  nu_ = def_.stages[0].dynamics->nu();
  np_ = def_.stages[0].dynamics->np();

  for (int t = 0; t < horizon; ++t) {
    const std::string stage = Indexed("stages", t);
    const Stage& s = def_.stages[t];
    if (!s.dynamics) throw InvalidProblemError(stage + ".dynamics", "is null");
    if (!s.cost) throw InvalidProblemError(stage + ".cost", "is null");
    CheckSize(stage + ".dynamics.nx", s.dynamics->nx(), nx_, "nx of stage 0");
    CheckSize(stage + ".dynamics.nu", s.dynamics->nu(), nu_, "nu of stage 0");
    CheckSize(stage + ".dynamics.np", s.dynamics->np(), np_, "np of stage 0");
    CheckSize(stage + ".cost.nx", s.cost->nx(), nx_, "nx");
    CheckSize(stage + ".cost.nu", s.cost->nu(), nu_, "nu");
    CheckSize(stage + ".cost.np", s.cost->np(), np_, "np");
    if (s.path_constraint) {
      CheckSize(stage + ".path_constraint.nx", s.path_constraint->nx(), nx_, "nx");
      CheckSize(stage + ".path_constraint.nu", s.path_constraint->nu(), nu_, "nu");
      CheckSize(stage + ".path_constraint.np", s.path_constraint->np(), np_, "np");
      total_path_constraints_ += s.path_constraint->nc();
    }
  }
  if (!def_.terminal_cost) throw InvalidProblemError("terminal_cost", "is null");
  CheckSize("terminal_cost.nx", def_.terminal_cost->nx(), nx_, "nx");
  CheckSize("terminal_cost.nu", def_.terminal_cost->nu(), 0, "0 (a terminal cost takes no control)");
  CheckSize("terminal_cost.np", def_.terminal_cost->np(), np_, "np");

  if (def_.terminal_constraint) {
    CheckSize("terminal_constraint.nx", def_.terminal_constraint->nx(), nx_, "nx");
    CheckSize("terminal_constraint.nu", def_.terminal_constraint->nu(), 0, "0 (a terminal constraint takes no control)");
    CheckSize("terminal_constraint.np", def_.terminal_constraint->np(), np_, "np");
  }
  if (def_.terminal_inequality) {
    CheckSize("terminal_inequality.nx", def_.terminal_inequality->nx(), nx_, "nx");
    CheckSize("terminal_inequality.nu", def_.terminal_inequality->nu(), 0, "0 (a terminal inequality takes no control)");
    CheckSize("terminal_inequality.np", def_.terminal_inequality->np(), np_, "np");
  }

  if (def_.initial_state) {
    CheckSize("initial_state.nx", def_.initial_state->nx(), nx_, "nx");
    CheckSize("initial_state.np", def_.initial_state->np(), np_, "np");
  } else {
    if (def_.x0.size() == 0 && nx_ > 0) throw InvalidProblemError("x0", "is empty and no initial_state model is given");
    CheckSize("x0", def_.x0.size(), nx_, "nx");
    CheckFinite("x0", def_.x0);
  }

  CheckSize("theta", def_.theta.size(), np_, "np");
  CheckFinite("theta", def_.theta);
  NormalizeBounds("theta_bounds", np_, def_.theta_bounds);
  for (int i = 0; i < np_; ++i) {
    if (def_.theta[i] < def_.theta_bounds.lower[i] || def_.theta[i] > def_.theta_bounds.upper[i]) {
      throw InvalidProblemError(Indexed("theta", i), "nominal value " + Str(def_.theta[i]) +
                                                         " lies outside theta_bounds [" +
                                                         Str(def_.theta_bounds.lower[i]) + ", " +
                                                         Str(def_.theta_bounds.upper[i]) + "]");
    }
  }

  if (def_.initial_state) {
    Vector x0(nx_);
    def_.initial_state->Evaluate(def_.theta, x0);
    CheckFinite("initial_state(theta)", x0);
  }

  NormalizeBounds("control_bounds", nu_, def_.control_bounds);
  // The per-stage lists are expanded privately: the stored definition keeps what was given, so a
  // copy of it with another box (or another horizon) means what it says.
  if (def_.stage_control_bounds.empty()) {
    control_bounds_.assign(horizon, def_.control_bounds);
  } else {
    CheckSize("stage_control_bounds", static_cast<Eigen::Index>(def_.stage_control_bounds.size()), horizon,
              "the horizon T");
    for (int t = 0; t < horizon; ++t) NormalizeBounds(Indexed("stage_control_bounds", t), nu_, def_.stage_control_bounds[t]);
    control_bounds_ = def_.stage_control_bounds;
  }
  NormalizeBounds("state_bounds", nx_, def_.state_bounds);
  if (def_.stage_state_bounds.empty()) {
    state_bounds_.assign(horizon, def_.state_bounds);
  } else {
    CheckSize("stage_state_bounds", static_cast<Eigen::Index>(def_.stage_state_bounds.size()), horizon,
              "the horizon T (entry t bounds x_{t+1})");
    for (int t = 0; t < horizon; ++t) NormalizeBounds(Indexed("stage_state_bounds", t), nx_, def_.stage_state_bounds[t]);
    state_bounds_ = def_.stage_state_bounds;
  }
  for (const Bounds& b : state_bounds_) has_state_bounds_ = has_state_bounds_ || b.IsBounded();

  if (def_.initial_controls.size() == 0) {
    def_.initial_controls = Matrix::Zero(nu_, horizon);
    for (int t = 0; t < horizon; ++t) {
      const Bounds& b = control_bounds_[t];
      def_.initial_controls.col(t) = def_.initial_controls.col(t).cwiseMax(b.lower).cwiseMin(b.upper);
    }
  } else {
    if (def_.initial_controls.rows() != nu_ || def_.initial_controls.cols() != horizon) {
      throw InvalidProblemError("initial_controls", "is " + std::to_string(def_.initial_controls.rows()) + " x " +
                                                        std::to_string(def_.initial_controls.cols()) +
                                                        ", expected nu x T = " + std::to_string(nu_) + " x " +
                                                        std::to_string(horizon));
    }
    if (!def_.initial_controls.allFinite()) throw InvalidProblemError("initial_controls", "has non-finite entries");
  }
  if (def_.initial_states.size() > 0) {
    if (def_.initial_states.rows() != nx_ || def_.initial_states.cols() != horizon + 1) {
      throw InvalidProblemError("initial_states", "is " + std::to_string(def_.initial_states.rows()) + " x " +
                                                      std::to_string(def_.initial_states.cols()) +
                                                      ", expected nx x (T+1) = " + std::to_string(nx_) + " x " +
                                                      std::to_string(horizon + 1));
    }
    if (!def_.initial_states.allFinite()) throw InvalidProblemError("initial_states", "has non-finite entries");
  }
  if (!(std::isfinite(def_.time_step) && def_.time_step >= 0.0)) {
    throw InvalidProblemError("time_step", "must be finite and >= 0, got " + Str(def_.time_step));
  }
  auto check_names = [&](const char* field, const std::vector<std::string>& names, int size, const char* what) {
    if (names.empty()) return;
    CheckSize(field, static_cast<Eigen::Index>(names.size()), size, what);
    for (size_t i = 0; i < names.size(); ++i) {
      if (names[i].empty() || names[i].find_first_of(",\n\"") != std::string::npos)
        throw InvalidProblemError(Indexed(field, static_cast<int>(i)),
                                  "must be non-empty, without commas, quotes or line breaks (it goes into CSV tables)");
    }
  };
  check_names("state_names", def_.state_names, nx_, "nx");
  check_names("control_names", def_.control_names, nu_, "nu");
  check_names("parameter_names", def_.parameter_names, np_, "np");
  if (def_.times.size() > 0) {
    CheckSize("times", def_.times.size(), horizon + 1, "T + 1 (t_0..t_T)");
    for (int k = 0; k <= horizon; ++k) {
      if (!std::isfinite(def_.times[k]) || (k > 0 && !(def_.times[k] > def_.times[k - 1])))
        throw InvalidProblemError(Indexed("times", k), "must be finite and greater than the time before it");
    }
  }
}

std::string Problem::state_name(int i) const {
  return def_.state_names.empty() ? "x[" + std::to_string(i) + "]" : def_.state_names[i];
}
std::string Problem::control_name(int i) const {
  return def_.control_names.empty() ? "u[" + std::to_string(i) + "]" : def_.control_names[i];
}
std::string Problem::parameter_name(int i) const {
  return def_.parameter_names.empty() ? "theta[" + std::to_string(i) + "]" : def_.parameter_names[i];
}

std::string Problem::ConstraintsBeyondBoxes() const {
  std::string kinds;
  auto add = [&](const char* kind) { kinds += (kinds.empty() ? "" : ", ") + std::string(kind); };
  if (has_terminal_constraint()) add("terminal equality constraints");
  if (terminal_inequality()) add("terminal inequalities");
  if (has_state_bounds_) add("state bounds");
  if (total_path_constraints_ > 0) add("path inequalities");
  return kinds;
}

void Problem::InitialState(const ConstVectorRef& theta, VectorRef x0) const {
  if (def_.initial_state) {
    def_.initial_state->Evaluate(theta, x0);
  } else {
    x0 = def_.x0;
  }
}

}  // namespace ocp
