#include "sqp_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <tuple>

#include "../filter_line_search.h"
#include "ocp/initial_guess.h"
#include "ocp/kkt_residual.h"
#include "ocp/shooting_form.h"
#include "ocp/timing.h"
#include "ocp/transcription_form.h"
#include "sparse_ldl.h"

namespace ocp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A number for a reason string (%g keeps tiny values readable).
std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// The KKT matrix [W + D, Jᵀ; J, -εI] of a TranscriptionForm as a full symmetric CSC pattern,
// with, for every Hessian / Jacobian / diagonal entry of the form, its position(s) in the values.
class KktMatrix {
 public:
  explicit KktMatrix(const TranscriptionForm& form) : n_(form.num_variables()), m_(form.num_constraints()) {
    const int N = n_ + m_;
    // (column, row, source): source < 0 is the diagonal -1 - i; then Hessian entries, then Jacobian.
    std::vector<std::tuple<int, int, int>> entries;
    const int nh = form.hessian_nonzeros(), nj = form.jacobian_nonzeros();
    for (int i = 0; i < N; ++i) entries.emplace_back(i, i, -1 - i);
    for (int k = 0; k < nh; ++k) {
      const int r = form.hessian_rows()[k], c = form.hessian_cols()[k];
      entries.emplace_back(c, r, k);
      if (r != c) entries.emplace_back(r, c, k);
    }
    for (int k = 0; k < nj; ++k) {
      const int r = n_ + form.jacobian_rows()[k], c = form.jacobian_cols()[k];
      entries.emplace_back(c, r, nh + k);
      entries.emplace_back(r, c, nh + k);
    }
    std::sort(entries.begin(), entries.end());
    std::vector<int> col_start(N + 1, 0), rows;
    diagonal_.assign(N, -1);
    hessian_.assign(nh, {});
    jacobian_.assign(nj, {});
    int last_col = -1, last_row = -1;
    for (const auto& [c, r, source] : entries) {
      if (c != last_col || r != last_row) {
        rows.push_back(r);
        ++col_start[c + 1];
        last_col = c;
        last_row = r;
      }
      const int position = static_cast<int>(rows.size()) - 1;
      if (source < 0) {
        diagonal_[-1 - source] = position;
      } else if (source < nh) {
        hessian_[source].push_back(position);
      } else {
        jacobian_[source - nh].push_back(position);
      }
    }
    std::partial_sum(col_start.begin(), col_start.end(), col_start.begin());
    values_.assign(rows.size(), 0.0);
    ldl_ = std::make_unique<SparseLdl>(std::move(col_start), std::move(rows));
  }

  // Assembles and factorises [W + diag(primal_diagonal), Jᵀ; J, -εI]; false on a zero pivot.
  bool Factor(const std::vector<double>& hessian, const std::vector<double>& jacobian, const Vector& primal_diagonal,
              double epsilon) {
    std::fill(values_.begin(), values_.end(), 0.0);
    for (size_t k = 0; k < hessian_.size(); ++k)
      for (int position : hessian_[k]) values_[position] += hessian[k];
    for (size_t k = 0; k < jacobian_.size(); ++k)
      for (int position : jacobian_[k]) values_[position] += jacobian[k];
    for (int i = 0; i < n_; ++i) values_[diagonal_[i]] += primal_diagonal[i];
    for (int j = 0; j < m_; ++j) values_[diagonal_[n_ + j]] -= epsilon;
    return ldl_->Factor(values_);
  }
  // True if the last factorisation has n positive and m negative pivots.
  bool HasCorrectInertia() const { return ldl_->positive_pivots() == n_ && ldl_->negative_pivots() == m_; }
  void Solve(Vector& rhs) const { ldl_->Solve(rhs); }

 private:
  int n_, m_;
  std::vector<int> diagonal_;
  std::vector<std::vector<int>> hessian_, jacobian_;
  std::vector<double> values_;
  std::unique_ptr<SparseLdl> ldl_;
};

// Jᵀ v and J v from the triplet values.
void JacobianTransposeTimes(const TranscriptionForm& form, const std::vector<double>& J, const Vector& v, Vector& out) {
  out.setZero(form.num_variables());
  for (int k = 0; k < form.jacobian_nonzeros(); ++k) out[form.jacobian_cols()[k]] += J[k] * v[form.jacobian_rows()[k]];
}
void JacobianTimes(const TranscriptionForm& form, const std::vector<double>& J, const Vector& v, Vector& out) {
  out.setZero(form.num_constraints());
  for (int k = 0; k < form.jacobian_nonzeros(); ++k) out[form.jacobian_rows()[k]] += J[k] * v[form.jacobian_cols()[k]];
}
// W v from the lower-triangle values.
void HessianTimes(const TranscriptionForm& form, const std::vector<double>& H, const Vector& v, Vector& out) {
  out.setZero(form.num_variables());
  for (int k = 0; k < form.hessian_nonzeros(); ++k) {
    const int r = form.hessian_rows()[k], c = form.hessian_cols()[k];
    out[r] += H[k] * v[c];
    if (r != c) out[c] += H[k] * v[r];
  }
}

// Largest α ∈ (0, 1] keeping s + α Δs ≥ (1 - τ) s for the finite components.
double FractionToBoundary(const Vector& s, const Vector& ds, const std::vector<bool>& active, double tau) {
  double alpha = 1.0;
  for (int i = 0; i < s.size(); ++i)
    if (active[i] && ds[i] < 0.0) alpha = std::min(alpha, -tau * s[i] / ds[i]);
  return alpha;
}

}  // namespace

bool SqpOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(tolerance > 0.0 && std::isfinite(tolerance))) return fail("tolerance must be finite and > 0");
  if (!(constraint_tolerance > 0.0 && std::isfinite(constraint_tolerance))) return fail("constraint_tolerance must be finite and > 0");
  if (!(acceptable_tolerance >= tolerance && std::isfinite(acceptable_tolerance)))
    return fail("acceptable_tolerance must be finite and >= tolerance");
  if (!(acceptable_constraint_tolerance >= constraint_tolerance && std::isfinite(acceptable_constraint_tolerance)))
    return fail("acceptable_constraint_tolerance must be finite and >= constraint_tolerance");
  if (acceptable_iterations < 0) return fail("acceptable_iterations must be >= 0 (0: off)");
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (max_qp_iterations < 1) return fail("max_qp_iterations must be >= 1");
  if (!(kkt_regularization > 0.0 && std::isfinite(kkt_regularization))) return fail("kkt_regularization must be finite and > 0");
  if (!(bound_push > 0.0 && bound_push < 0.5)) return fail("bound_push must lie in (0, 0.5)");
  if (max_restarts < 0) return fail("max_restarts must be >= 0");
  if (max_restorations < 0) return fail("max_restorations must be >= 0");
  if (max_restoration_iterations < 1) return fail("max_restoration_iterations must be >= 1");
  if (!(multiplier_init_max >= 0.0)) return fail("multiplier_init_max must be >= 0 (0: lambda starts at 0)");
  if (!(restoration_penalty > 0.0 && std::isfinite(restoration_penalty)))
    return fail("restoration_penalty must be finite and > 0");
  if (!(kkt_certification_tolerance >= 0.0 && std::isfinite(kkt_certification_tolerance)))
    return fail("kkt_certification_tolerance must be finite and >= 0");
  return true;
}

SqpSolver::SqpSolver(Problem problem, SqpOptions options) : problem_(std::move(problem)), options_(options) {}

SolveReport SqpSolver::Solve() { return Solve(problem_.initial_controls(), problem_.nominal_theta(), problem_.initial_states());
}

SolveReport SqpSolver::Solve(const Matrix& initial_controls, const Vector& initial_theta,
                              const Matrix& initial_states) {
  SolveReport report = SolveUnchecked(initial_controls, initial_theta, initial_states);
  ApplyStatusRule(&report);  // solve_report.h: one rule for every solver's status
  return report;
}

SolveReport SqpSolver::SolveUnchecked(const Matrix& initial_controls, const Vector& initial_theta,
                                  const Matrix& initial_states) {
  const Clock::time_point start = Clock::now();
  SolveReport report;
  report.solver = options_.optimize_parameters ? "sqp" : "sqp-fixed-theta";
  report.derivative_source = DerivativeSourceName(problem_.dynamics(0).derivative_source());
  if (!ValidateSolveInputs(options_, problem_, initial_controls, initial_theta, report)) return report;
  const TranscriptionForm form(problem_);
  if (form.gauss_newton_hessian()) report.derivative_source += " (no second derivatives: Gauss-Newton Hessian)";
  const int n = form.num_variables(), m = form.num_constraints();
  Vector z;
  if (!form.InitialGuess(initial_controls, initial_theta, initial_states, z)) {
    report.status = initial_states.size() > 0 ? SolveStatus::kInvalidProblem : SolveStatus::kDiverged;
    report.reason = initial_states.size() > 0 ? "initial guess: X is not a finite nx x (T+1) matrix"
                                             : "initial rollout is not finite";
    return report;
  }
  report.initial_cost = form.Objective(z.data());

  // Bounds (θ fixed if asked), and a start strictly inside them.
  Vector lo, hi;
  form.VariableBounds(lo, hi);
  const int np = problem_.np();
  std::vector<bool> fixed(n, false), has_lo(n), has_hi(n);
  if (!options_.optimize_parameters)
    for (int i = form.theta_offset(); i < form.theta_offset() + np; ++i) fixed[i] = true;
  for (int i = 0; i < n; ++i) {
    if (lo[i] == hi[i]) fixed[i] = true;
    has_lo[i] = !fixed[i] && std::isfinite(lo[i]);
    has_hi[i] = !fixed[i] && std::isfinite(hi[i]);
  }
  auto push_inside = [&](Vector& at) {
    for (int i = 0; i < n; ++i) {
      const double push_lo = has_lo[i] ? options_.bound_push * std::max(1.0, std::abs(lo[i])) : 0.0;
      const double push_hi = has_hi[i] ? options_.bound_push * std::max(1.0, std::abs(hi[i])) : 0.0;
      if (has_lo[i] && has_hi[i]) {
        const double room = 0.25 * (hi[i] - lo[i]);
        at[i] = std::clamp(at[i], lo[i] + std::min(push_lo, room), hi[i] - std::min(push_hi, room));
      } else if (has_lo[i]) {
        at[i] = std::max(at[i], lo[i] + push_lo);
      } else if (has_hi[i]) {
        at[i] = std::min(at[i], hi[i] - push_hi);
      }
    }
  };
  push_inside(z);

  KktMatrix kkt(form);
  std::vector<double> hess(form.hessian_nonzeros()), jac(form.jacobian_nonzeros());
  // Fixed variables (θ when not optimised, equal bounds) are taken out of the QP exactly: their
  // Hessian rows/columns and Jacobian columns are zeroed in the matrix that is factorised, and
  // their diagonal is 1 with a zero right-hand side, so d_i = 0.
  std::vector<double> hess_free(hess.size()), jac_free(jac.size());
  auto mask_fixed = [&] {
    for (int k = 0; k < form.hessian_nonzeros(); ++k)
      hess_free[k] = fixed[form.hessian_rows()[k]] || fixed[form.hessian_cols()[k]] ? 0.0 : hess[k];
    for (int k = 0; k < form.jacobian_nonzeros(); ++k) jac_free[k] = fixed[form.jacobian_cols()[k]] ? 0.0 : jac[k];
  };
  Vector g(n), c(m), lambda = Vector::Zero(m), zl = Vector::Zero(n), zu = Vector::Zero(n);
  for (int i = 0; i < n; ++i) {
    if (has_lo[i]) zl[i] = 1.0;
    if (has_hi[i]) zu[i] = 1.0;
  }
  Vector Jt_l(n), Wd(n), Jd(m), rhs(n + m), d(n), y(m), ql(n), qu(n), dd(n), dql(n), dqu(n), sl(n), su(n), diag(n);
  // Predictor directions and the line search's saved iterate, sized once (no allocation per iteration).
  Vector dd_aff(n), dql_aff(n), dqu_aff(n), z_old(n), lambda_old(m), zl_old(n), zu_old(n);
  double delta = 0.0, f = 0.0;
  FilterLineSearch filter;
  double eval_s = 0.0, factor_s = 0.0, line_s = 0.0;

  auto evaluate = [&](const Vector& at, bool with_hessian) {
    const auto t = Clock::now();
    f = form.Objective(at.data());
    form.ObjectiveGradient(at.data(), g.data());
    form.Constraints(at.data(), c.data());
    form.JacobianValues(at.data(), jac.data());
    if (with_hessian) form.HessianValues(at.data(), 1.0, lambda.data(), hess.data());
    eval_s += SecondsSince(t);
  };
  // Ipopt's KKT error (unscaled quantities, s_max = 100) at (z, λ, ζ) with current f, g, c, J.
  auto kkt_error = [&](double* stationarity) {
    JacobianTransposeTimes(form, jac, lambda, Jt_l);
    double stat = 0.0, compl_ = 0.0, multipliers = lambda.lpNorm<1>();
    for (int i = 0; i < n; ++i) {
      if (fixed[i]) continue;
      stat = std::max(stat, std::abs(g[i] + Jt_l[i] - zl[i] + zu[i]));
      if (has_lo[i]) compl_ = std::max(compl_, zl[i] * (z[i] - lo[i]));
      if (has_hi[i]) compl_ = std::max(compl_, zu[i] * (hi[i] - z[i]));
      multipliers += zl[i] + zu[i];
    }
    *stationarity = stat;
    const double s_d = std::max(100.0, multipliers / (n + m)) / 100.0;
    const double s_c = std::max(100.0, (zl.lpNorm<1>() + zu.lpNorm<1>()) / n) / 100.0;
    return std::max({stat / s_d, c.lpNorm<Eigen::Infinity>(), compl_ / s_c});
  };
  int restarts = 0, restorations = 0, restoration_steps = 0;  // restoration_steps: its QPs (not in iterations)
  auto finish = [&](SolveStatus status, const std::string& reason) {
    report.status = status;
    report.reason = reason;
    if (restarts > 0)
      report.reason += " (" + std::to_string(restarts) + (restarts == 1 ? " restart" : " restarts") +
                       ": multipliers and filter reset)";
    if (restorations > 0)
      report.reason += " (feasibility restorations: " + std::to_string(restorations) + ", with " +
                       std::to_string(restoration_steps) + " accepted steps besides the iterations)";
    form.Unpack(z, report.states, report.controls, report.theta);
    report.cost = form.Objective(z.data());
    report.max_defect = form.MaxDefect(z.data());
    report.max_bound_violation = ShootingForm(problem_).InequalityViolation(report.states, report.controls, report.theta);
    report.timing = {eval_s, factor_s, line_s, SecondsSince(start)};
    return report;
  };

  // The last word on a failure nothing got past: the independent KKT check at z. Measured:
  // lift_cruise_landing with θ held, the line search failing after three restarts at the
  // optimum (J within 8e-8 of Ipopt's, KKT error 1.4e-8) while the SQP's own stationarity,
  // with the restarts' multipliers, read 6.5.
  auto finish_failure = [&](const std::string& reason) {
    if (options_.kkt_certification_tolerance <= 0.0) return finish(SolveStatus::kNumericalFailure, reason);
    Matrix X, U;
    Vector theta;
    form.Unpack(z, X, U, theta);
    const KktCertification kkt = CertifyByKktError(form, X, U, theta, !options_.optimize_parameters,
                                                   options_.kkt_certification_tolerance);
    if (kkt.certified) return finish(SolveStatus::kConverged, "acceptable: " + reason + kkt.text);
    return finish(SolveStatus::kNumericalFailure, reason + kkt.text);
  };

  // Restart where the QP or the line search fails: the multipliers (λ = 0, bound multipliers 1,
  // as at the start), the Hessian shift and the filter's entries start afresh at the current
  // iterate; h_max stays the start's, as Ipopt's θ_max (FilterLineSearch::Restart: set again to
  // 1e4 × the current violation, it let the quadrotor with θ free accept defects of 5e4 after
  // three restarts, and the SQP failed in its QP at J = 5619; now it converges). A
  // failure there typically follows multipliers that grew with a nonconvex Hessian (the
  // acrobot: dual infeasibility 1e2 → 7e5 in six iterations); with λ = 0 the next Hessian is the
  // cost's. At most max_restarts times; each is counted in the reason. (A rollout of the
  // current controls, open loop or under LQR feedback toward the states, was measured as a
  // restoration instead and did worse on the acrobot: the rolled-out swing-ups cost 1e3–1e4.)
  auto restart_multipliers = [&] {
    lambda.setZero();
    for (int i = 0; i < n; ++i) {
      zl[i] = has_lo[i] ? 1.0 : 0.0;
      zu[i] = has_hi[i] ? 1.0 : 0.0;
    }
    delta = 0.0;
    evaluate(z, true);
  };
  auto restart = [&] {
    if (restarts >= options_.max_restarts) return false;
    restart_multipliers();
    filter.Restart(c.lpNorm<1>());
    ++restarts;
    return true;
  };

  // The QP at the current z, g, c, J and Hessian values: primal-dual interior point with
  // inertia-correcting δ (raised here when the factorisation asks). Its KKT error sets the
  // QP tolerance. False if it did not converge (the residuals are in qp_primal, ...).
  double qp_primal = kInf, qp_dual = kInf, qp_complementarity = kInf;  // the QP's last residuals
  // Where they are largest: a constraint row, a variable, a bound pair (lower or upper).
  int qp_worst_primal = -1, qp_worst_dual = -1, qp_worst_pair = -1;
  bool qp_worst_pair_lower = true;
  // The QP iteration at which its iterate became non-finite (-1: never). NaN residuals would
  // otherwise read as 0 in the comparisons below and the report (measured: hang_glider at T = 50).
  int qp_nonfinite_iteration = -1;
  Vector extra_diagonal = Vector::Zero(n);  // added to W (the restoration phase's D_R²; else 0)
  // The restoration QP's relaxation ε_R = 1/ρ of J d + c = 0 (0 in the SQP's own QPs): its
  // primal residual is J d + c − ε_R y and its KKT matrix carries −(ε + ε_R)I, so it solves
  // the penalised QP  min q(d) + (ρ/2)‖J d + c‖²  (y = ρ (J d + c)), feasible for any J, c.
  double constraint_relaxation = 0.0;
  auto solve_qp = [&](double error) {
    mask_fixed();
    bool qp_ok = false;
    qp_nonfinite_iteration = -1;
    for (int attempt = 0; attempt < 30 && !qp_ok; ++attempt) {
      d.setZero();
      y = lambda;
      ql = zl;
      qu = zu;
      int count = 0;  // number of finite bounds (complementarity pairs)
      for (int i = 0; i < n; ++i) count += has_lo[i] + has_hi[i];
      bool inertia_ok = true;
      for (int k = 0; k < options_.max_qp_iterations; ++k) {
        if (!(d.allFinite() && y.allFinite() && ql.allFinite() && qu.allFinite())) {
          qp_nonfinite_iteration = k;
          break;
        }
        // Residuals of the QP's KKT conditions.
        HessianTimes(form, hess, d, Wd);
        Wd.array() += extra_diagonal.array() * d.array();
        JacobianTransposeTimes(form, jac, y, Jt_l);
        JacobianTimes(form, jac, d, Jd);
        double r_dual = 0.0, r_primal = 0.0, avg = 0.0, worst_product = -1.0;
        for (int j = 0; j < m; ++j) {
          const double v = std::abs(Jd[j] + c[j] - constraint_relaxation * y[j]);
          if (v > r_primal) r_primal = v, qp_worst_primal = j;
        }
        for (int i = 0; i < n; ++i) {
          sl[i] = has_lo[i] ? z[i] + d[i] - lo[i] : 1.0;
          su[i] = has_hi[i] ? hi[i] - z[i] - d[i] : 1.0;
          if (has_lo[i]) {
            avg += ql[i] * sl[i];
            if (ql[i] * sl[i] > worst_product) worst_product = ql[i] * sl[i], qp_worst_pair = i, qp_worst_pair_lower = true;
          }
          if (has_hi[i]) {
            avg += qu[i] * su[i];
            if (qu[i] * su[i] > worst_product) worst_product = qu[i] * su[i], qp_worst_pair = i, qp_worst_pair_lower = false;
          }
          if (fixed[i]) continue;
          const double v = std::abs(Wd[i] + delta * d[i] + g[i] + Jt_l[i] - ql[i] + qu[i]);
          if (v > r_dual) r_dual = v, qp_worst_dual = i;
        }
        avg = count > 0 ? avg / count : 0.0;
        qp_primal = r_primal;
        qp_dual = r_dual;
        qp_complementarity = avg;
        const double qp_tol = 0.01 * std::min(1e-2, std::max(options_.tolerance, 0.1 * error));
        const double dual_scale = std::max(1.0, g.lpNorm<Eigen::Infinity>());
        if (r_dual <= qp_tol * dual_scale && r_primal <= qp_tol && avg <= qp_tol) {
          qp_ok = true;
          break;
        }
        if (options_.verbose)
          std::fprintf(stderr, "   qp %3d r_dual %.2e r_primal %.2e avg %.2e tol %.1e\n", k, r_dual, r_primal, avg, qp_tol);
        // Mehrotra predictor-corrector: one factorisation, two solves. With complementarity
        // targets r_lo, r_hi (ζ s → r), the reduced Newton system is
        //   (W + δI + Σ) Δd + Jᵀ Δy = -r_dual + r_lo/s_lo - r_hi/s_hi,   J Δd - εΔy = -(J d + c).
        for (int i = 0; i < n; ++i)
          diag[i] = fixed[i] ? 1.0 : delta + extra_diagonal[i] + (has_lo[i] ? ql[i] / sl[i] : 0.0) + (has_hi[i] ? qu[i] / su[i] : 0.0);
        const auto t = Clock::now();
        const bool factored =
            kkt.Factor(hess_free, jac_free, diag, options_.kkt_regularization + constraint_relaxation);
        if (!factored || !kkt.HasCorrectInertia()) {
          inertia_ok = false;
          factor_s += SecondsSince(t);
          break;
        }
        // target(i, lower) is the complementarity target r of bound i; the solve fills dd, dql, dqu.
        auto newton = [&](const auto& target) {
          for (int i = 0; i < n; ++i) {
            rhs[i] = fixed[i] ? 0.0
                              : -(Wd[i] + delta * d[i] + g[i] + Jt_l[i] - ql[i] + qu[i]) +
                                    (has_lo[i] ? target(i, true) / sl[i] : 0.0) -
                                    (has_hi[i] ? target(i, false) / su[i] : 0.0);
          }
          rhs.tail(m) = -(Jd + c - constraint_relaxation * y);
          kkt.Solve(rhs);
          dd = rhs.head(n);
          for (int i = 0; i < n; ++i) {
            if (fixed[i]) dd[i] = 0.0;
            dql[i] = has_lo[i] ? (target(i, true) - ql[i] * dd[i]) / sl[i] : 0.0;
            dqu[i] = has_hi[i] ? (target(i, false) + qu[i] * dd[i]) / su[i] : 0.0;
          }
        };
        // Predictor (affine scaling, target 0).
        newton([&](int i, bool lower) { return lower ? -ql[i] * sl[i] : -qu[i] * su[i]; });
        const double ap = std::min(FractionToBoundary(sl, dd, has_lo, 1.0), FractionToBoundary(su, -dd, has_hi, 1.0));
        const double ad = std::min(FractionToBoundary(ql, dql, has_lo, 1.0), FractionToBoundary(qu, dqu, has_hi, 1.0));
        double mu_affine = 0.0;
        for (int i = 0; i < n; ++i) {
          if (has_lo[i]) mu_affine += (sl[i] + ap * dd[i]) * (ql[i] + ad * dql[i]);
          if (has_hi[i]) mu_affine += (su[i] - ap * dd[i]) * (qu[i] + ad * dqu[i]);
        }
        mu_affine = count > 0 ? mu_affine / count : 0.0;
        const double sigma = avg > 0.0 ? std::pow(std::min(1.0, mu_affine / avg), 3) : 0.0;
        const double mu = std::max(sigma * avg, 0.1 * qp_tol);
        // Corrector: target σμ - Δs_aff Δζ_aff (Δs_lo = Δd, Δs_hi = -Δd).
        dd_aff = dd;
        dql_aff = dql;
        dqu_aff = dqu;
        newton([&](int i, bool lower) {
          return lower ? mu - ql[i] * sl[i] - dd_aff[i] * dql_aff[i] : mu - qu[i] * su[i] + dd_aff[i] * dqu_aff[i];
        });
        factor_s += SecondsSince(t);
        const double alpha_p = std::min(FractionToBoundary(sl, dd, has_lo, 0.995), FractionToBoundary(su, -dd, has_hi, 0.995));
        const double alpha_d = std::min(FractionToBoundary(ql, dql, has_lo, 0.995), FractionToBoundary(qu, dqu, has_hi, 0.995));
        d += alpha_p * dd;
        y += alpha_d * rhs.tail(m);
        ql += alpha_d * dql;
        qu += alpha_d * dqu;
      }
      if (qp_nonfinite_iteration >= 0) break;
      if (!inertia_ok) {
        delta = delta == 0.0 ? 1e-8 : 10.0 * delta;
        if (delta > 1e20) break;
        continue;
      }
      if (!qp_ok) break;
    }
    return qp_ok;
  };

  // Feasibility restoration, where the line search fails at an infeasible iterate (Ipopt's
  // remedy, here in a simple form): from z_R, Gauss-Newton steps toward c(z) = 0 of least
  // weighted distance, the QP  min ½ ‖D_R (z + d − z_R)‖² + (ρ/2) ‖J d + c‖²  s.t.
  // z_lo ≤ z + d ≤ z_hi  (D_R = diag(min(1, 1/|z_R|)), Ipopt's scaling; ρ = restoration_penalty),
  // each backtracked on ‖c‖₁, until ‖c‖₁ ≤
  // 1e-3 ‖c(z_R)‖₁ and the filter (which z_R joins) accepts the point, or for at most
  // max_restoration_iterations QPs (then the filter restarts at the point reached, if ‖c‖₁ fell
  // by 10 %). The multipliers start afresh. Measured on the acrobot from rest (T = 100): a full
  // SQP step raised ‖c‖∞ from 0.95 to 241, after which every step was rejected and restarts did
  // not help (failure at J = 60.9). Leaving at Ipopt's 0.9 ‖c(z_R)‖₁ left ‖c‖∞ at 14 and the SQP
  // failed again; the 30 steps took ‖c‖₁ from 307 to 2.8 (steps of 1/32 to 1: the dynamics are
  // far from linear there), and from that point the SQP reaches Ipopt's optimum, 18.623.
  // The linearised constraints are a penalty, not an equality, because with the bounds they can
  // be inconsistent — exactly where restoration is needed (measured: COPS' robot arm from t_f = 1,
  // u = 0, whose QPs and equality-constrained restoration QPs all failed after one step).
  Vector z_restoration(n), distance_weight(n);
  auto restore = [&] {
    if (restorations >= options_.max_restorations) return false;
    ++restorations;
    const double h_start = c.lpNorm<1>();
    filter.Add(f, h_start);
    z_restoration = z;
    for (int i = 0; i < n; ++i) distance_weight[i] = std::pow(std::min(1.0, 1.0 / std::abs(z[i])), 2);
    for (int k = 0; k < options_.max_restoration_iterations; ++k) {
      // The restoration QP's data in the SQP's buffers: a zero Hessian plus the diagonal D_R²,
      // g = D_R² (z − z_R), fresh multipliers.
      std::fill(hess.begin(), hess.end(), 0.0);
      extra_diagonal = distance_weight;
      for (int i = 0; i < n; ++i) g[i] = distance_weight[i] * (z[i] - z_restoration[i]);
      lambda.setZero();
      for (int i = 0; i < n; ++i) {
        zl[i] = has_lo[i] ? 1.0 : 0.0;
        zu[i] = has_hi[i] ? 1.0 : 0.0;
      }
      delta = 0.0;
      const double h_now = c.lpNorm<1>();
      constraint_relaxation = 1.0 / options_.restoration_penalty;
      const bool qp_ok = solve_qp(h_now);
      constraint_relaxation = 0.0;
      extra_diagonal.setZero();
      if (!qp_ok) break;
      double alpha = 1.0;
      bool decreased = false;
      z_old = z;
      for (; alpha >= 1e-8; alpha *= 0.5) {
        z = z_old + alpha * d;
        form.Constraints(z.data(), c.data());
        if (c.allFinite() && c.lpNorm<1>() <= (1.0 - 1e-4 * alpha) * h_now) {
          decreased = true;
          break;
        }
      }
      if (!decreased) {
        z = z_old;
        break;
      }
      ++restoration_steps;
      evaluate(z, false);
      if (options_.verbose)
        std::fprintf(stderr, "  restoration %2d ||c||_1 %.3e (from %.3e) step %.3g f %.6e filter-acceptable %d\n", k,
                     c.lpNorm<1>(), h_start, alpha, f, filter.Acceptable(f, c.lpNorm<1>()) ? 1 : 0);
      if (c.lpNorm<1>() <= 1e-3 * h_start && filter.Acceptable(f, c.lpNorm<1>())) {
        restart_multipliers();
        return true;
      }
    }
    // Not acceptable to the filter within max_restoration_iterations: if ‖c‖₁ came down by 10 %
    // at least, the SQP starts afresh there (multipliers and filter, as a restart does); else
    // the restoration failed.
    restart_multipliers();
    if (!(c.lpNorm<1>() <= 0.9 * h_start)) return false;
    filter.Restart(c.lpNorm<1>());
    return true;
  };

  // Ipopt's least-squares multipliers at the start: λ minimising ‖∇f + Jᵀλ − ζ_lo + ζ_hi‖, from
  // [I, Jᵀ; J, −εI] [w; λ] = [−(∇f − ζ_lo + ζ_hi); 0], kept if ‖λ‖∞ ≤ multiplier_init_max (else
  // λ = 0, as Ipopt's constr_mult_init_max). With λ = 0 the first Hessian is the cost's alone:
  // nothing where the cost is a terminal state (the hang glider's range), so the first QPs are
  // LPs regularised only by δ, with steps as long as the filter accepts (measured: the range
  // ran from 1323 to 7370 m in 50 iterations, then the QP failed; with them: Ipopt's optimum).
  auto least_squares_multipliers = [&] {
    if (options_.multiplier_init_max <= 0.0 || m == 0) return;
    mask_fixed();
    std::fill(hess_free.begin(), hess_free.end(), 0.0);
    diag.setOnes();
    if (!kkt.Factor(hess_free, jac_free, diag, options_.kkt_regularization)) return;
    for (int i = 0; i < n; ++i) rhs[i] = fixed[i] ? 0.0 : -(g[i] - zl[i] + zu[i]);
    rhs.tail(m).setZero();
    kkt.Solve(rhs);
    if (rhs.tail(m).allFinite() && rhs.tail(m).lpNorm<Eigen::Infinity>() <= options_.multiplier_init_max) {
      lambda = rhs.tail(m);
      evaluate(z, true);  // the Hessian at these λ
    }
  };
  evaluate(z, true);
  least_squares_multipliers();
  int acceptable_run = 0;  // consecutive iterations at the acceptable level
  for (int iteration = 0;; ++iteration) {
    double stationarity = 0.0;
    const double error = kkt_error(&stationarity);
    report.stationarity = stationarity;
    report.history.push_back({iteration, SecondsSince(start), f, c.lpNorm<Eigen::Infinity>(), stationarity,
                              iteration == 0 ? 0.0 : report.history.back().step, delta});
    if (options_.verbose)
      std::fprintf(stderr, "sqp it %3d f %.10e inf_pr %.2e inf_du %.2e delta %.1e step %.3g\n", iteration, f,
                   c.lpNorm<Eigen::Infinity>(), stationarity, delta, report.history.size() > 1 ? report.history[report.history.size() - 2].step : 0.0);
    if (!std::isfinite(error)) return finish(SolveStatus::kDiverged, "non-finite function or derivative values");
    if (error <= options_.tolerance && c.lpNorm<Eigen::Infinity>() <= options_.constraint_tolerance)
      return finish(SolveStatus::kConverged, "KKT error below tolerance (Ipopt's scaled definition)");
    const bool acceptable = error <= options_.acceptable_tolerance &&
                            c.lpNorm<Eigen::Infinity>() <= options_.acceptable_constraint_tolerance;
    acceptable_run = acceptable ? acceptable_run + 1 : 0;
    if (options_.acceptable_iterations > 0 && acceptable_run >= options_.acceptable_iterations) {
      char text[160];
      std::snprintf(text, sizeof text,
                    "solved to acceptable level: KKT error %.2e <= acceptable_tolerance for %d iterations "
                    "(tolerance %.0e not reached)",
                    error, acceptable_run, options_.tolerance);
      return finish(SolveStatus::kConverged, text);
    }
    if (iteration == options_.max_iterations)
      return finish(SolveStatus::kMaxIterations, "reached max_iterations = " + std::to_string(options_.max_iterations));
    report.iterations = iteration + 1;

    // ---- QP by primal-dual interior point, with inertia-correcting δ ----
    const bool qp_ok = solve_qp(error);
    const bool infeasible = c.lpNorm<Eigen::Infinity>() > options_.constraint_tolerance;
    if (!qp_ok) {
      if (infeasible && restore()) continue;
      if (restart()) continue;
      auto at = [](int index, const std::string& words) { return index >= 0 ? " (largest: " + words + ")" : ""; };
      if (qp_nonfinite_iteration >= 0)
        return finish_failure("QP subproblem did not converge: its iterate became non-finite at QP iteration " +
                              std::to_string(qp_nonfinite_iteration) + " (Hessian shift delta " + Num(delta) +
                              "; the last SQP iterate's KKT error " + Num(error) + ")");
      return finish_failure(
          "QP subproblem did not converge: last primal residual " + Num(qp_primal) +
              at(qp_worst_primal, form.DescribeConstraint(qp_worst_primal)) + ", dual residual " + Num(qp_dual) +
              at(qp_worst_dual, form.DescribeVariable(qp_worst_dual)) + ", mean complementarity " +
              Num(qp_complementarity) +
              at(qp_worst_pair, std::string(qp_worst_pair_lower ? "lower" : "upper") + " bound of " +
                                    form.DescribeVariable(qp_worst_pair)) +
              (delta > 1e20 ? ", inertia not corrected by delta up to 1e20" : "") + " (Hessian shift delta " +
              Num(delta) + ")");
    }

    // ---- filter line search (Wächter & Biegler 2006, the rule Ipopt uses; filter_line_search.h) ----
    const auto ls = Clock::now();
    const double theta_now = c.lpNorm<1>(), slope = g.dot(d);
    if (iteration == 0) filter.Reset(theta_now);  // h_max, h_min fixed once, as Ipopt's
    z_old = z;
    lambda_old = lambda;
    zl_old = zl;
    zu_old = zu;
    const double f_old = f;
    const double alpha_min = 1e-12;
    double alpha = 1.0;
    bool accepted = false, f_type = false;
    while (alpha >= alpha_min) {
      z = z_old + alpha * d;
      const auto te = Clock::now();
      const double f_trial = form.Objective(z.data());
      form.Constraints(z.data(), c.data());
      eval_s += SecondsSince(te);
      const double theta_trial = c.allFinite() ? c.lpNorm<1>() : kInf;
      const FilterLineSearch::Verdict verdict = filter.Judge(f_old, theta_now, slope, alpha, f_trial, theta_trial);
      accepted = verdict != FilterLineSearch::Verdict::kRejected;
      f_type = verdict == FilterLineSearch::Verdict::kFType;
      if (accepted) break;
      alpha *= 0.5;
    }
    if (accepted) {
      if (!f_type) filter.Add(f_old, theta_now);
      lambda = lambda_old + alpha * (y - lambda_old);
      zl = zl_old + alpha * (ql - zl_old);
      zu = zu_old + alpha * (qu - zu_old);
    }
    line_s += SecondsSince(ls);
    if (!accepted) {
      z = z_old;
      lambda = lambda_old;
      zl = zl_old;
      zu = zu_old;
      f = f_old;
      evaluate(z, true);
      if (infeasible && restore()) continue;
      if (restart()) continue;
      return finish_failure("filter line search failed (step below 1e-12)");
    }
    report.history.back().step = alpha;
    evaluate(z, true);
    delta = delta > 0.0 ? delta / 3.0 : 0.0;
    if (delta < 1e-20) delta = 0.0;
  }
}

}  // namespace ocp
