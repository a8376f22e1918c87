#include "ipopt_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpIpoptCalculatedQuantities.hpp>
#include <IpRegOptions.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <mutex>

#include "ocp/initial_guess.h"
#include "ocp/kkt_residual.h"
#include "ocp/shooting_form.h"
#include "ocp/timing.h"
#include "ocp/transcription_form.h"

namespace ocp {
namespace {


// The TNLP adapter: forwards every callback to the TranscriptionForm, times them, and keeps
// the iteration log and the final point.
class TranscriptionTnlp final : public Ipopt::TNLP {
 public:
  // fix_parameters: θ's bounds collapse to its starting value (Ipopt then treats it as fixed).
  TranscriptionTnlp(const TranscriptionForm& form, Vector start, bool fix_parameters, SolveReport& report,
                    Clock::time_point t0)
      : form_(form), start_(std::move(start)), report_(report), t0_(t0) {
    form_.VariableBounds(lower_, upper_);
    if (fix_parameters) {
      const int np = form_.problem().np(), theta = form_.theta_offset();
      lower_.segment(theta, np) = upper_.segment(theta, np) = start_.segment(theta, np);
    }
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = form_.num_variables();
    m = form_.num_constraints();
    nnz_jac = form_.jacobian_nonzeros();
    nnz_h = form_.hessian_nonzeros();
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    for (Ipopt::Index i = 0; i < n; ++i) {
      x_l[i] = std::isfinite(lower_[i]) ? lower_[i] : -2e19;  // Ipopt's "infinite" bounds
      x_u[i] = std::isfinite(upper_[i]) ? upper_[i] : 2e19;
    }
    for (Ipopt::Index j = 0; j < m; ++j) g_l[j] = g_u[j] = 0.0;
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number*, Ipopt::Number*,
                          Ipopt::Index, bool init_lambda, Ipopt::Number*) override {
    if (!init_x || init_z || init_lambda) return false;  // only primal starts are provided
    for (Ipopt::Index i = 0; i < n; ++i) x[i] = start_[i];
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    const auto t = Clock::now();
    f = form_.Objective(x);
    eval_seconds_ += SecondsSince(t);
    return std::isfinite(f);
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    const auto t = Clock::now();
    form_.ObjectiveGradient(x, g);
    eval_seconds_ += SecondsSince(t);
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    const auto t = Clock::now();
    form_.Constraints(x, g);
    eval_seconds_ += SecondsSince(t);
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index nele, Ipopt::Index* rows,
                  Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      for (Ipopt::Index k = 0; k < nele; ++k) {
        rows[k] = form_.jacobian_rows()[k];
        cols[k] = form_.jacobian_cols()[k];
      }
      return true;
    }
    const auto t = Clock::now();
    form_.JacobianValues(x, values);
    eval_seconds_ += SecondsSince(t);
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number sigma, Ipopt::Index, const Ipopt::Number* lambda,
              bool, Ipopt::Index nele, Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      for (Ipopt::Index k = 0; k < nele; ++k) {
        rows[k] = form_.hessian_rows()[k];
        cols[k] = form_.hessian_cols()[k];
      }
      return true;
    }
    const auto t = Clock::now();
    form_.HessianValues(x, sigma, lambda, values);
    eval_seconds_ += SecondsSince(t);
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number obj, Ipopt::Number inf_pr,
                             Ipopt::Number inf_du, Ipopt::Number, Ipopt::Number, Ipopt::Number regularization,
                             Ipopt::Number, Ipopt::Number alpha_pr, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    report_.history.push_back({iter, SecondsSince(t0_), obj, inf_pr, inf_du, alpha_pr, regularization});
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number obj, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities* cq) override {
    solution_ = Eigen::Map<const Vector>(x, n);
    objective_ = obj;
    if (cq != nullptr) {
      dual_infeasibility_ = cq->unscaled_curr_dual_infeasibility(Ipopt::NORM_MAX);
      constraint_violation_ = cq->unscaled_curr_nlp_constraint_violation(Ipopt::NORM_MAX);
      nlp_error_ = cq->curr_nlp_error();
    }
  }

  const Vector& solution() const { return solution_; }
  const Vector& lower() const { return lower_; }  // z's bounds as Ipopt sees them (θ collapsed if fixed)
  const Vector& upper() const { return upper_; }
  double objective() const { return objective_; }
  double dual_infeasibility() const { return dual_infeasibility_; }
  double constraint_violation() const { return constraint_violation_; }
  double nlp_error() const { return nlp_error_; }  // scaled: what "tol" is compared with
  double eval_seconds() const { return eval_seconds_; }

 private:
  const TranscriptionForm& form_;
  Vector start_, lower_, upper_, solution_;
  SolveReport& report_;
  Clock::time_point t0_;
  double objective_ = std::numeric_limits<double>::quiet_NaN();
  double dual_infeasibility_ = std::numeric_limits<double>::quiet_NaN();
  double constraint_violation_ = std::numeric_limits<double>::quiet_NaN();
  double nlp_error_ = std::numeric_limits<double>::quiet_NaN();
  double eval_seconds_ = 0.0;
};

// Ipopt's return codes as a SolveStatus and words.
SolveStatus MapStatus(Ipopt::ApplicationReturnStatus s, std::string* reason) {
  switch (s) {
    case Ipopt::Solve_Succeeded: *reason = "Ipopt: optimal solution found (Solve_Succeeded)"; return SolveStatus::kConverged;
    case Ipopt::Solved_To_Acceptable_Level:
      *reason = "Ipopt: solved to acceptable level (acceptable_tol)";
      return SolveStatus::kConverged;
    case Ipopt::Maximum_Iterations_Exceeded:
      *reason = "Ipopt: maximum iterations exceeded";
      return SolveStatus::kMaxIterations;
    case Ipopt::Maximum_CpuTime_Exceeded: *reason = "Ipopt: maximum CPU time exceeded"; return SolveStatus::kMaxIterations;
    case Ipopt::Diverging_Iterates: *reason = "Ipopt: diverging iterates"; return SolveStatus::kDiverged;
    case Ipopt::Infeasible_Problem_Detected:
      *reason = "Ipopt: converged to a point of local infeasibility (Infeasible_Problem_Detected)";
      return SolveStatus::kNumericalFailure;
    case Ipopt::Search_Direction_Becomes_Too_Small:
      *reason = "Ipopt: search direction becomes too small";
      return SolveStatus::kNumericalFailure;
    case Ipopt::Restoration_Failed: *reason = "Ipopt: restoration phase failed"; return SolveStatus::kNumericalFailure;
    case Ipopt::Error_In_Step_Computation:
      *reason = "Ipopt: error in step computation";
      return SolveStatus::kNumericalFailure;
    case Ipopt::Invalid_Number_Detected:
      *reason = "Ipopt: invalid number (NaN/Inf) in a function or derivative";
      return SolveStatus::kDiverged;
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      *reason = "Ipopt: not enough degrees of freedom";
      return SolveStatus::kInvalidProblem;
    case Ipopt::Invalid_Problem_Definition: *reason = "Ipopt: invalid problem definition"; return SolveStatus::kInvalidProblem;
    case Ipopt::Invalid_Option: *reason = "Ipopt: invalid option"; return SolveStatus::kInvalidOptions;
    default: *reason = "Ipopt: return status " + std::to_string(static_cast<int>(s)); return SolveStatus::kNumericalFailure;
  }
}

}  // namespace

bool IpoptOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(tolerance > 0.0 && std::isfinite(tolerance))) return fail("tolerance must be finite and > 0");
  if (!(acceptable_tolerance >= tolerance && std::isfinite(acceptable_tolerance)))
    return fail("acceptable_tolerance must be finite and >= tolerance");
  if (!(constraint_tolerance > 0.0 && std::isfinite(constraint_tolerance))) return fail("constraint_tolerance must be finite and > 0");
  if (!(kkt_certification_tolerance >= 0.0 && std::isfinite(kkt_certification_tolerance)))
    return fail("kkt_certification_tolerance must be finite and >= 0");
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (print_level < 0 || print_level > 12) return fail("print_level must lie in [0, 12]");
  if (mu_strategy != "adaptive" && mu_strategy != "monotone") return fail("mu_strategy must be adaptive or monotone");
  // Ipopt 3.11's list (which of them the installed library has is Ipopt's to say at the solve).
  static const char* const kLinearSolvers[] = {"ma27", "ma57", "ma77", "ma86", "ma97", "pardiso", "wsmp", "mumps", "custom"};
  if (std::find(std::begin(kLinearSolvers), std::end(kLinearSolvers), linear_solver) == std::end(kLinearSolvers))
    return fail("linear_solver '" + linear_solver + "' is not one of Ipopt's: ma27, ma57, ma77, ma86, ma97, pardiso, wsmp, mumps, custom");
  return true;
}

IpoptSolver::IpoptSolver(Problem problem, IpoptOptions options) : problem_(std::move(problem)), options_(std::move(options)) {}

SolveReport IpoptSolver::Solve() { return Solve(problem_.initial_controls(), problem_.nominal_theta(), problem_.initial_states());
}

SolveReport IpoptSolver::Solve(const Matrix& initial_controls, const Vector& initial_theta,
                              const Matrix& initial_states) {
  SolveReport report = SolveUnchecked(initial_controls, initial_theta, initial_states);
  ApplyStatusRule(&report);  // solve_report.h: one rule for every solver's status
  return report;
}

SolveReport IpoptSolver::SolveUnchecked(const Matrix& initial_controls, const Vector& initial_theta,
                                  const Matrix& initial_states) {
  const Clock::time_point start = Clock::now();
  SolveReport report;
  report.solver = options_.exact_hessian ? "ipopt" : "ipopt-lbfgs";
  if (!options_.optimize_parameters) report.solver += "-fixed-theta";
  report.derivative_source = DerivativeSourceName(problem_.dynamics(0).derivative_source());
  if (!ValidateSolveInputs(options_, problem_, initial_controls, initial_theta, report)) return report;
  const TranscriptionForm form(problem_);
  if (options_.exact_hessian && form.gauss_newton_hessian())
    report.derivative_source += " (no second derivatives: Gauss-Newton Hessian)";
  Vector z0;
  if (!form.InitialGuess(initial_controls, initial_theta, initial_states, z0)) {
    report.status = initial_states.size() > 0 ? SolveStatus::kInvalidProblem : SolveStatus::kDiverged;
    report.reason = initial_states.size() > 0 ? "initial guess: X is not a finite nx x (T+1) matrix"
                                             : "initial rollout is not finite";
    return report;
  }
  report.initial_cost = form.Objective(z0.data());

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *app->Options();
  // Every setter's answer is checked: Ipopt keeps its default for a value it rejects (a bad
  // linear_solver ran MUMPS and reported converged), so the first rejected option is named.
  std::string rejected;
  auto check = [&](bool ok, const std::string& name, const std::string& value) {
    if (!ok && rejected.empty()) rejected = name + " = " + value;
  };
  auto set_string = [&](const std::string& k, const std::string& v) { check(o.SetStringValue(k, v), k, v); };
  auto set_number = [&](const std::string& k, double v) { check(o.SetNumericValue(k, v), k, std::to_string(v)); };
  auto set_integer = [&](const std::string& k, int v) { check(o.SetIntegerValue(k, v), k, std::to_string(v)); };
  set_string("sb", "yes");  // no banner
  set_number("tol", options_.tolerance);
  set_number("acceptable_tol", options_.acceptable_tolerance);
  set_number("constr_viol_tol", options_.constraint_tolerance);
  set_integer("max_iter", options_.max_iterations);
  set_integer("print_level", options_.print_level);
  set_string("mu_strategy", options_.mu_strategy);
  set_string("linear_solver", options_.linear_solver);
  set_string("hessian_approximation", options_.exact_hessian ? "exact" : "limited-memory");
  // Ipopt relaxes the bounds by bound_relax_factor and, by default, moves its final iterate onto
  // the original ones afterwards, without looking at the constraints: on the cart-pole with θ
  // free (θ at bounds of 0.01–0.1, defects sensitive to them) that projection opened a defect of
  // 2.8e-6 at a "Solve_Succeeded". The iterate is taken as Ipopt converged it and projected
  // below only where the projection keeps the defects near tolerance (a user's setting wins).
  set_string("honor_original_bounds", "no");
  for (const auto& [k, v] : options_.string_options) set_string(k, v);
  for (const auto& [k, v] : options_.numeric_options) set_number(k, v);
  for (const auto& [k, v] : options_.integer_options) set_integer(k, v);
  if (!rejected.empty()) {
    report.status = SolveStatus::kInvalidOptions;
    report.reason = "Ipopt rejected the option " + rejected;
    return report;
  }
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    report.status = SolveStatus::kInvalidOptions;
    report.reason = "Ipopt could not initialise with these options";
    return report;
  }

  Ipopt::SmartPtr<TranscriptionTnlp> nlp = new TranscriptionTnlp(form, z0, !options_.optimize_parameters, report, start);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  report.status = MapStatus(status, &report.reason);
  // Ipopt stops on a tiny step where round-off holds the KKT error above tol (measured on
  // alpha_pinene: scaled error 4.5e-8 with gradients of order 1e6). A point that meets
  // acceptable_tol and the strict constraint tolerance is what Ipopt would call acceptable had it
  // stayed there for acceptable_iter iterations: converged, saying so; any other is not.
  if (status == Ipopt::Search_Direction_Becomes_Too_Small && nlp->nlp_error() <= options_.acceptable_tolerance &&
      nlp->constraint_violation() <= options_.constraint_tolerance) {
    char words[200];
    std::snprintf(words, sizeof words,
                  "Ipopt: search direction too small at an acceptable point (scaled KKT error %.2g <= "
                  "acceptable_tol, constraint violation %.2g)",
                  nlp->nlp_error(), nlp->constraint_violation());
    report.status = SolveStatus::kConverged;
    report.reason = words;
  }
  report.timing.total_s = SecondsSince(start);
  report.timing.derivatives_s = nlp->eval_seconds();
  report.timing.backward_s = report.timing.total_s - report.timing.derivatives_s;  // KKT factorisation and the rest
  report.iterations = report.history.empty() ? 0 : report.history.back().iteration;
  if (nlp->solution().size() == form.num_variables()) {
    Vector z = nlp->solution();
    const Vector projected = z.cwiseMax(nlp->lower()).cwiseMin(nlp->upper());
    const double defect = form.MaxDefect(z.data()), projected_defect = form.MaxDefect(projected.data());
    // Kept within 10 × constraint_tolerance: defects of that order are the projection's round-off
    // at a bound (measured: 1.8e-8 on the acrobot, Bryson–Denham's state bound at T = 200); the
    // cart-pole's 2.8e-6 was 280 ×.
    if (projected_defect <= 10.0 * std::max(options_.constraint_tolerance, defect)) {
      z = projected;
    } else if (report.status == SolveStatus::kConverged) {
      char words[200];
      std::snprintf(words, sizeof words,
                    " (Ipopt's iterate, within bound_relax_factor of the bounds: projected on them, its defects "
                    "would be %.2g)",
                    projected_defect);
      report.reason += words;
    }
    form.Unpack(z, report.states, report.controls, report.theta);
    report.cost = form.Objective(z.data());
    report.max_defect = form.MaxDefect(z.data());
    report.max_bound_violation = ShootingForm(problem_).InequalityViolation(report.states, report.controls, report.theta);
    report.stationarity = nlp->dual_infeasibility();
    // Where Ipopt's multipliers cannot judge its tiny step (measured: the steering problem with
    // t_f held, a feasibility problem whose cost is constant: 169 iterations, dual infeasibility
    // 2e-6, KKT error 7e-15 by the check), the independent check can.
    if (status == Ipopt::Search_Direction_Becomes_Too_Small && report.status != SolveStatus::kConverged &&
        options_.kkt_certification_tolerance > 0.0) {
      const KktCertification kkt = CertifyByKktError(form, report.states, report.controls, report.theta,
                                                     !options_.optimize_parameters, options_.kkt_certification_tolerance);
      if (kkt.certified) {
        report.status = SolveStatus::kConverged;
        report.reason = "acceptable: " + report.reason + kkt.text;
      } else {
        report.reason += kkt.text;
      }
    }
  }
  return report;
}

IpoptOptionKind IpoptOptionKindOf(const std::string& name) {
  // Ipopt's registry of options, built once (an application registers them all).
  static std::mutex mutex;
  static Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  const std::lock_guard<std::mutex> lock(mutex);
  const Ipopt::SmartPtr<const Ipopt::RegisteredOption> option = app->RegOptions()->GetOption(name);
  if (!Ipopt::IsValid(option)) return IpoptOptionKind::kUnknown;
  switch (option->Type()) {
    case Ipopt::OT_Number: return IpoptOptionKind::kNumber;
    case Ipopt::OT_Integer: return IpoptOptionKind::kInteger;
    case Ipopt::OT_String: return IpoptOptionKind::kString;
    default: return IpoptOptionKind::kUnknown;
  }
}

}  // namespace ocp
