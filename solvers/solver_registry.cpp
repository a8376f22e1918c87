#include "solver_registry.h"

#include <cerrno>
#include <cstdlib>
#include <functional>

#include "ceres/ceres_estimator.h"
#include "ddp/augmented_lagrangian.h"
#include "ddp/pddp_solver.h"
#include "ipopt/ipopt_solver.h"
#include "nlopt/bilevel_solver.h"
#include "nlopt/reduced_space_solver.h"
#include "sqp/sqp_solver.h"

namespace ocp {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
std::string Strip(const std::string& s, const std::string& suffix) {
  return EndsWith(s, suffix) ? s.substr(0, s.size() - suffix.size()) : s;
}

// Strict value parsers: the whole text must be the value.
double ParseDouble(const std::string& key, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE)
    throw std::invalid_argument("option " + key + ": '" + text + "' is not a number");
  return v;
}
int ParseInt(const std::string& key, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || v < -2147483647L || v > 2147483647L)
    throw std::invalid_argument("option " + key + ": '" + text + "' is not an integer");
  return static_cast<int>(v);
}
bool ParseBool(const std::string& key, const std::string& text) {
  if (text == "true" || text == "1" || text == "yes") return true;
  if (text == "false" || text == "0" || text == "no") return false;
  throw std::invalid_argument("option " + key + ": '" + text + "' is not true/false");
}

// A table of named setters for one options struct.
template <class Options>
using Setters = std::map<std::string, std::function<void(Options&, const std::string& key, const std::string& value)>>;

#define OCP_DOUBLE(field) {#field, [](auto& o, const std::string& k, const std::string& v) { o.field = ParseDouble(k, v); }}
#define OCP_INT(field) {#field, [](auto& o, const std::string& k, const std::string& v) { o.field = ParseInt(k, v); }}
#define OCP_BOOL(field) {#field, [](auto& o, const std::string& k, const std::string& v) { o.field = ParseBool(k, v); }}

template <class Options>
void AddPddpSetters(Setters<Options>& s, const std::string& prefix, PddpOptions& (*get)(Options&)) {
  auto d = [&](const char* name, double PddpOptions::*field) {
    s[prefix + name] = [get, field](Options& o, const std::string& k, const std::string& v) { get(o).*field = ParseDouble(k, v); };
  };
  auto i = [&](const char* name, int PddpOptions::*field) {
    s[prefix + name] = [get, field](Options& o, const std::string& k, const std::string& v) { get(o).*field = ParseInt(k, v); };
  };
  i("max_iterations", &PddpOptions::max_iterations);
  d("feasibility_tolerance", &PddpOptions::feasibility_tolerance);
  d("gradient_tolerance", &PddpOptions::gradient_tolerance);
  d("cost_tolerance", &PddpOptions::cost_tolerance);
  d("decrement_tolerance", &PddpOptions::decrement_tolerance);
  d("kkt_certification_tolerance", &PddpOptions::kkt_certification_tolerance);
  d("initial_regularization", &PddpOptions::initial_regularization);
  d("min_regularization", &PddpOptions::min_regularization);
  d("max_regularization", &PddpOptions::max_regularization);
  d("regularization_factor", &PddpOptions::regularization_factor);
  d("regularization_decrease_step", &PddpOptions::regularization_decrease_step);
  d("regularization_increase_step", &PddpOptions::regularization_increase_step);
  d("min_regularization_factor", &PddpOptions::min_regularization_factor);
  d("gauss_newton_regularization", &PddpOptions::gauss_newton_regularization);
  d("armijo", &PddpOptions::armijo);
  d("divergence_threshold", &PddpOptions::divergence_threshold);
  i("max_line_search_steps", &PddpOptions::max_line_search_steps);
  i("threads", &PddpOptions::threads);
  i("active_set_sweeps", &PddpOptions::active_set_sweeps);
  s[prefix + "verbose"] = [get](Options& o, const std::string& k, const std::string& v) { get(o).verbose = ParseBool(k, v); };
  s[prefix + "linear_update"] = [get](Options& o, const std::string& k, const std::string& v) {
    get(o).linear_update = ParseBool(k, v);
  };
  s[prefix + "track_state_guess"] = [get](Options& o, const std::string& k, const std::string& v) {
    get(o).track_state_guess = ParseBool(k, v);
  };
  s[prefix + "theta_curvature"] = [get](Options& o, const std::string& k, const std::string& v) {
    get(o).theta_curvature = ParseBool(k, v);
  };
  s[prefix + "gauss_newton_fallback"] = [get](Options& o, const std::string& k, const std::string& v) {
    get(o).gauss_newton_fallback = ParseBool(k, v);
  };
}

const Setters<PddpOptions>& PddpSetters() {
  static const Setters<PddpOptions> s = [] {
    Setters<PddpOptions> s;
    AddPddpSetters<PddpOptions>(s, "", [](PddpOptions& o) -> PddpOptions& { return o; });
    return s;
  }();
  return s;
}
const Setters<AugmentedLagrangianOptions>& AlSetters() {
  static const Setters<AugmentedLagrangianOptions> s = [] {
    Setters<AugmentedLagrangianOptions> s = {OCP_DOUBLE(constraint_tolerance), OCP_DOUBLE(initial_inner_tolerance),
                                             OCP_DOUBLE(initial_penalty),
                                             OCP_DOUBLE(penalty_factor),       OCP_DOUBLE(max_penalty),
                                             OCP_INT(max_outer_iterations),    OCP_DOUBLE(state_bound_funnel),
                                             OCP_BOOL(verbose)};
    AddPddpSetters<AugmentedLagrangianOptions>(
        s, "inner.", [](AugmentedLagrangianOptions& o) -> PddpOptions& { return o.inner; });
    return s;
  }();
  return s;
}
const Setters<IpoptOptions>& IpoptSetters() {
  static const Setters<IpoptOptions> s = {
      OCP_DOUBLE(tolerance), OCP_DOUBLE(acceptable_tolerance), OCP_DOUBLE(constraint_tolerance),
      OCP_DOUBLE(kkt_certification_tolerance), OCP_INT(max_iterations), OCP_INT(print_level), OCP_BOOL(exact_hessian),
      {"mu_strategy", [](IpoptOptions& o, const std::string&, const std::string& v) { o.mu_strategy = v; }},
      {"linear_solver", [](IpoptOptions& o, const std::string&, const std::string& v) { o.linear_solver = v; }}};
  return s;
}
const Setters<SqpOptions>& SqpSetters() {
  static const Setters<SqpOptions> s = {OCP_DOUBLE(tolerance),         OCP_DOUBLE(constraint_tolerance),
                                        OCP_DOUBLE(acceptable_tolerance), OCP_DOUBLE(acceptable_constraint_tolerance),
                                        OCP_INT(acceptable_iterations),
                                        OCP_INT(max_iterations),       OCP_INT(max_qp_iterations),
                                        OCP_INT(max_restarts),         OCP_INT(max_restorations),
                                        OCP_INT(max_restoration_iterations), OCP_DOUBLE(restoration_penalty),
                                        OCP_DOUBLE(multiplier_init_max),
                                        OCP_DOUBLE(kkt_regularization), OCP_DOUBLE(bound_push),
                                        OCP_DOUBLE(kkt_certification_tolerance), OCP_BOOL(verbose)};
  return s;
}
const Setters<CeresEstimatorOptions>& CeresSetters() {
  static const Setters<CeresEstimatorOptions> s = {
      OCP_INT(max_iterations),         OCP_DOUBLE(function_tolerance),      OCP_DOUBLE(gradient_tolerance),
      OCP_DOUBLE(parameter_tolerance), OCP_DOUBLE(stationarity_tolerance),  OCP_DOUBLE(zero_residual_tolerance),
      OCP_INT(threads),                OCP_BOOL(verbose),
      {"linear_solver", [](CeresEstimatorOptions& o, const std::string&, const std::string& v) { o.linear_solver = v; }},
      {"jacobians", [](CeresEstimatorOptions& o, const std::string& k, const std::string& v) {
         if (v != "model" && v != "numeric") throw std::invalid_argument("option " + k + ": '" + v + "' is not model or numeric");
         o.jacobians = v == "model" ? CeresEstimatorOptions::Jacobians::kModel : CeresEstimatorOptions::Jacobians::kNumericDiff;
       }}};
  return s;
}
const Setters<NloptReducedOptions>& ReducedSetters() {
  static const Setters<NloptReducedOptions> s = {
      OCP_DOUBLE(gradient_tolerance), OCP_DOUBLE(relative_cost_tolerance), OCP_DOUBLE(relative_step_tolerance),
      OCP_INT(max_evaluations),       OCP_INT(lbfgs_memory),               OCP_DOUBLE(kkt_certification_tolerance),
      OCP_BOOL(verbose)};
  return s;
}
const Setters<BilevelOptions>& BilevelSetters() {
  static const Setters<BilevelOptions> s = [] {
    Setters<BilevelOptions> s = {OCP_DOUBLE(gradient_tolerance),      OCP_DOUBLE(relative_cost_tolerance),
                                 OCP_DOUBLE(relative_step_tolerance), OCP_INT(max_outer_evaluations),
                                 OCP_BOOL(verbose)};
    AddPddpSetters<BilevelOptions>(s, "inner.", [](BilevelOptions& o) -> PddpOptions& { return o.inner; });
    return s;
  }();
  return s;
}
#undef OCP_DOUBLE
#undef OCP_INT
#undef OCP_BOOL

// "a, b, c": the settable names, for error messages.
template <class Options>
std::string KnownNames(const Setters<Options>& setters) {
  std::string known;
  for (const auto& [name, setter] : setters) known += (known.empty() ? "" : ", ") + name;
  return known;
}

template <class Options>
void Apply(const std::string& solver, const Setters<Options>& setters, const SolverSettings& settings, Options& o) {
  for (const auto& [key, value] : settings) {
    const auto it = setters.find(key);
    if (it == setters.end())
      throw std::invalid_argument("unknown option '" + key + "' for solver " + solver + " (known: " + KnownNames(setters) + ")");
    it->second(o, solver + "." + key, value);
  }
  // Each value's rule (ranges, finiteness, names) is checked here too, so that a plan with a bad
  // setting stops before its first solve instead of filling its table with invalid_options.
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("bad setting for solver " + solver + ": " + why);
}
template <class Options>
std::vector<std::string> Names(const Setters<Options>& setters) {
  std::vector<std::string> names;
  for (const auto& [name, setter] : setters) names.push_back(name);
  return names;
}

// The DDP family's options for a base name (ddp, ilqr, pddp, pddp-gn, each with -ms).
PddpOptions DdpFamily(const std::string& name) {
  PddpOptions o;
  o.multiple_shooting = EndsWith(name, "-ms");
  const std::string base = Strip(name, "-ms");
  o.optimize_parameters = base == "pddp" || base == "pddp-gn";
  if (base == "ilqr" || base == "pddp-gn") o.second_order = PddpOptions::SecondOrder::kGaussNewton;
  return o;
}

// Builds and runs (run = true) or only configures (run = false) a solver.
SolveReport Dispatch(const std::string& name, const Problem* problem, const SolverSettings& settings) {
  const SolverInfo& info = FindSolver(name);
  const bool run = problem != nullptr;
  if (info.form == "shooting") {
    if (EndsWith(name, "-al")) {
      AugmentedLagrangianOptions o;
      o.inner = DdpFamily(Strip(name, "-al"));
      Apply(name, AlSetters(), settings, o);
      return run ? AugmentedLagrangianSolver(*problem, o).Solve() : SolveReport{};
    }
    PddpOptions o = DdpFamily(name);
    Apply(name, PddpSetters(), settings, o);
    return run ? PddpSolver(*problem, o).Solve() : SolveReport{};
  }
  const bool fixed_theta = EndsWith(name, "-fixed-theta");
  const std::string base = Strip(name, "-fixed-theta");
  if (base == "ipopt") {
    IpoptOptions o;
    o.optimize_parameters = !fixed_theta;
    // Ours first; any other name is Ipopt's own option, parsed as Ipopt registers it.
    SolverSettings ours;
    for (const auto& [key, value] : settings) {
      const std::string qualified = name + "." + key;
      if (IpoptSetters().count(key)) {
        ours.emplace(key, value);
        continue;
      }
      switch (IpoptOptionKindOf(key)) {
        case IpoptOptionKind::kNumber: o.numeric_options.emplace_back(key, ParseDouble(qualified, value)); break;
        case IpoptOptionKind::kInteger: o.integer_options.emplace_back(key, ParseInt(qualified, value)); break;
        case IpoptOptionKind::kString: o.string_options.emplace_back(key, value); break;
        case IpoptOptionKind::kUnknown:
          throw std::invalid_argument("unknown option '" + key + "' for solver " + name + " (known: " +
                                      KnownNames(IpoptSetters()) + ", or any option of Ipopt's own)");
      }
    }
    Apply(name, IpoptSetters(), ours, o);
    return run ? IpoptSolver(*problem, o).Solve() : SolveReport{};
  }
  if (base == "sqp") {
    SqpOptions o;
    o.optimize_parameters = !fixed_theta;
    Apply(name, SqpSetters(), settings, o);
    return run ? SqpSolver(*problem, o).Solve() : SolveReport{};
  }
  if (info.form == "least-squares") {
    CeresEstimatorOptions o;
    if (name == "ceres-single-shooting") o.formulation = CeresEstimatorOptions::Formulation::kSingleShooting;
    Apply(name, CeresSetters(), settings, o);
    if (!run) return SolveReport{};
    if (!problem->least_squares_window()) {
      SolveReport report;
      report.solver = name;
      report.status = SolveStatus::kInvalidProblem;
      report.reason = name + " takes estimation windows only (a task built by LeastSquaresForm); " + problem->name() +
                      " is not one";
      return report;
    }
    return CeresEstimator(LeastSquaresForm(*problem->least_squares_window()), o).Solve();
  }
  if (info.form == "reduced-space") {
    NloptReducedOptions o;
    o.optimize_parameters = !fixed_theta;
    o.algorithm = base == "slsqp"   ? NloptReducedOptions::Algorithm::kSlsqp
                  : base == "lbfgs" ? NloptReducedOptions::Algorithm::kLbfgs
                                    : NloptReducedOptions::Algorithm::kMma;
    Apply(name, ReducedSetters(), settings, o);
    return run ? NloptReducedSolver(*problem, o).Solve() : SolveReport{};
  }
  BilevelOptions o;
  o.outer = base == "bilevel-lbfgs"   ? BilevelOptions::Outer::kLbfgs
            : base == "bilevel-slsqp" ? BilevelOptions::Outer::kSlsqp
                                      : BilevelOptions::Outer::kBobyqa;
  Apply(name, BilevelSetters(), settings, o);
  return run ? BilevelSolver(*problem, o).Solve() : SolveReport{};
}

}  // namespace

const std::vector<SolverInfo>& AllSolvers() {
  static const std::vector<SolverInfo> solvers = [] {
    std::vector<SolverInfo> s = {
        {"ddp", "shooting", "DDP, full second order, theta fixed"},
        {"ilqr", "shooting", "iLQR (Gauss-Newton DDP), theta fixed"},
        {"pddp", "shooting", "Parameterized DDP: controls and theta in one second-order sweep"},
        {"pddp-gn", "shooting", "PDDP with Gauss-Newton dynamics terms"},
    };
    for (const std::string base : {"ddp", "ilqr", "pddp", "pddp-gn"})
      s.push_back({base + "-ms", "shooting", base + " by multiple shooting: states free, gaps closed along the iterations"});
    for (const std::string base : {"ddp", "ilqr", "pddp", "pddp-gn", "ddp-ms", "ilqr-ms", "pddp-ms", "pddp-gn-ms"})
      s.push_back({base + "-al", "shooting", base + " in an augmented-Lagrangian loop (terminal equalities, state bounds, path inequalities)"});
    s.push_back({"ipopt", "transcription", "Ipopt 3.11 (MUMPS) on the transcription, exact sparse Hessian"});
    s.push_back({"ipopt-fixed-theta", "transcription", "Ipopt with theta held at its initial value"});
    s.push_back({"sqp", "transcription", "sparse SQP: interior-point QPs, AMD+LDL KKT, filter line search"});
    s.push_back({"sqp-fixed-theta", "transcription", "sparse SQP with theta held at its initial value"});
    for (const std::string base : {"slsqp", "lbfgs", "mma"}) {
      s.push_back({base, "reduced-space", "NLopt LD_" + std::string(base == "slsqp" ? "SLSQP" : base == "lbfgs" ? "LBFGS" : "MMA") +
                                              " on J(U, theta) with the adjoint gradient"});
      s.push_back({base + "-fixed-theta", "reduced-space", "the same on J(U) with theta fixed"});
    }
    s.push_back({"ceres", "least-squares", "Ceres (Levenberg-Marquardt) on an estimation window, full-state residuals"});
    s.push_back({"ceres-single-shooting", "least-squares",
                 "Ceres on the window's single-shooting form: unknowns (theta, x_0), no process noise"});
    s.push_back({"bilevel-lbfgs", "bilevel", "NLopt LD_LBFGS on theta around DDP (envelope gradient)"});
    s.push_back({"bilevel-slsqp", "bilevel", "NLopt LD_SLSQP on theta around DDP (envelope gradient)"});
    s.push_back({"bilevel-bobyqa", "bilevel", "NLopt LN_BOBYQA (derivative-free) on theta around DDP"});
    return s;
  }();
  return solvers;
}

const SolverInfo& FindSolver(const std::string& name) {
  std::string known;
  for (const SolverInfo& s : AllSolvers()) {
    if (s.name == name) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw std::invalid_argument("unknown solver '" + name + "' (known: " + known + ")");
}

std::vector<std::string> SolverOptionNames(const std::string& name) {
  const SolverInfo& info = FindSolver(name);
  if (info.form == "shooting") return EndsWith(name, "-al") ? Names(AlSetters()) : Names(PddpSetters());
  const std::string base = Strip(name, "-fixed-theta");
  if (base == "ipopt") return Names(IpoptSetters());
  if (base == "sqp") return Names(SqpSetters());
  if (info.form == "reduced-space") return Names(ReducedSetters());
  if (info.form == "least-squares") return Names(CeresSetters());
  return Names(BilevelSetters());
}

void ValidateSolverSettings(const std::string& name, const SolverSettings& settings) {
  Dispatch(name, nullptr, settings);
}

SolveReport RunSolver(const std::string& name, const Problem& problem, const SolverSettings& settings) {
  return Dispatch(name, &problem, settings);
}

}  // namespace ocp
