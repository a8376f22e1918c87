#include "ocp/kkt_residual.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace ocp {

bool KktResidualOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (!(active_tolerance >= 0.0 && std::isfinite(active_tolerance)))
    return fail("active_tolerance must be finite and >= 0");
  if (!(max_dual_scale >= 1.0 && std::isfinite(max_dual_scale))) return fail("max_dual_scale must be finite and >= 1");
  if (max_active_set_passes < 0) return fail("max_active_set_passes must be >= 0");
  return true;
}

namespace {

enum class Activity { kFree, kLower, kUpper, kFixed };

KktResidual NotComputed(std::string reason) {
  KktResidual r;
  r.reason = std::move(reason);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.primal = r.dual = r.complementarity = r.error = nan;
  return r;
}

}  // namespace

KktResidual ComputeKktResidual(const TranscriptionForm& form, const Matrix& X, const Matrix& U,
                               const ConstVectorRef& theta, const KktResidualOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return NotComputed("invalid options: " + why);
  const Problem& p = form.problem();
  const int T = p.horizon();
  if (X.rows() != p.nx() || X.cols() != T + 1) return NotComputed("X must be nx x (T + 1)");
  if (U.rows() != p.nu() || U.cols() != T) return NotComputed("U must be nu x T");
  if (theta.size() != p.np()) return NotComputed("theta must have np entries");
  if (!X.allFinite() || !U.allFinite() || !theta.allFinite()) return NotComputed("the trajectory is not finite");

  const int n = form.num_variables(), m = form.num_constraints();
  const Vector z = form.Pack(X, U, theta);
  Vector lower, upper;
  form.VariableBounds(lower, upper);
  Vector gradient(n), c(m), values(form.jacobian_nonzeros());
  form.ObjectiveGradient(z.data(), gradient.data());
  form.Constraints(z.data(), c.data());
  form.JacobianValues(z.data(), values.data());
  if (!gradient.allFinite() || !c.allFinite() || !values.allFinite())
    return NotComputed("the objective gradient or the constraints are not finite at the trajectory");

  KktResidual r;
  r.computed = true;
  r.primal = m > 0 ? c.cwiseAbs().maxCoeff() : 0.0;
  for (int i = 0; i < n; ++i) r.primal = std::max({r.primal, lower[i] - z[i], z[i] - upper[i]});

  std::vector<Activity> activity(n, Activity::kFree);
  // The roles a variable can take at a residual r_i = (∇f + ∂cᵀλ)_i: free, adding |r_i| to the
  // dual residual; active at its lower bound if r_i ≥ 0 (ν = r_i), adding ν · (z_i − lo_i) to
  // the complementarity; at its upper bound likewise if r_i ≤ 0. Any choice gives a valid
  // (λ, ν), so each variable takes the cheapest (Ipopt's NLP error weighs both by 1 / s_d).
  // While λ is fitted only variables near a bound (`near`) may be active: one far from its
  // bound taken out of the fit would leave its residual to λ's other rows, and be cheap as
  // "active" only because its distance is below 1. The error is evaluated with `choose`.
  // Held variables (equal bounds, or θ under theta_fixed) are fixed: no residual.
  auto distance = [&](int i, Activity role) {
    return std::max(0.0, role == Activity::kLower ? z[i] - lower[i] : upper[i] - z[i]);
  };
  auto near = [&](int i, Activity role) {
    const double bound = role == Activity::kLower ? lower[i] : upper[i];
    return std::isfinite(bound) && distance(i, role) <= options.active_tolerance * std::max(1.0, std::abs(bound));
  };
  auto choose = [&](int i, double r_i) {
    if (activity[i] == Activity::kFixed) return Activity::kFixed;
    Activity best = Activity::kFree;
    double cost = std::abs(r_i);
    for (const Activity role : {Activity::kLower, Activity::kUpper}) {
      const bool bounded = std::isfinite(role == Activity::kLower ? lower[i] : upper[i]);
      const bool sign = role == Activity::kLower ? r_i >= 0.0 : r_i <= 0.0;
      if (!bounded || !sign) continue;
      if (std::abs(r_i) * distance(i, role) < cost) {
        best = role;
        cost = std::abs(r_i) * distance(i, role);
      }
    }
    return best;
  };
  // Starting roles: near a bound is active there; the fit below revises them.
  for (int i = 0; i < n; ++i) {
    if (lower[i] == upper[i]) activity[i] = Activity::kFixed;
    else if (near(i, Activity::kLower)) activity[i] = Activity::kLower;
    else if (near(i, Activity::kUpper)) activity[i] = Activity::kUpper;
  }
  if (options.theta_fixed) {
    for (int i = 0; i < p.np(); ++i) activity[form.theta_offset() + i] = Activity::kFixed;
  }

  // The full Jacobian once; each pass keeps its free columns.
  using Triplet = Eigen::Triplet<double>;
  using Sparse = Eigen::SparseMatrix<double>;
  std::vector<Triplet> triplets;
  triplets.reserve(values.size());
  double row_scale = 1.0;  // max ‖row‖² of ∂c: the scale of the shift below
  {
    Vector row_norms = Vector::Zero(m);
    for (int k = 0; k < values.size(); ++k) {
      triplets.emplace_back(form.jacobian_rows()[k], form.jacobian_cols()[k], values[k]);
      row_norms[form.jacobian_rows()[k]] += values[k] * values[k];
    }
    if (m > 0) row_scale = std::max(1.0, row_norms.maxCoeff());
  }
  Sparse J(m, n);
  J.setFromTriplets(triplets.begin(), triplets.end());

  // The error of the estimate (λ, ν(λ)): each variable in its cheapest valid role at λ.
  struct Estimate {
    double dual = 0.0, complementarity = 0.0, dual_scale = 1.0, error = INFINITY;
    int active_bounds = 0;
    Vector lambda;
  };
  auto evaluate = [&](const Vector& lambda, const Vector& residual) {
    Estimate e;
    double nu_l1 = 0.0;  // bound multipliers: ν_lower = residual ≥ 0, ν_upper = −residual ≥ 0
    for (int i = 0; i < n; ++i) {
      const Activity role = choose(i, residual[i]);  // valid for any λ
      if (role == Activity::kFree) {
        e.dual = std::max(e.dual, std::abs(residual[i]));
      } else if (role != Activity::kFixed) {
        ++e.active_bounds;
        const double nu = std::abs(residual[i]);
        nu_l1 += nu;
        e.complementarity = std::max(e.complementarity, nu * distance(i, role));
      }
    }
    const double average = (lambda.lpNorm<1>() + nu_l1) / std::max(1, m + n);
    e.dual_scale = std::max(options.max_dual_scale, average) / options.max_dual_scale;
    e.error = std::max({e.dual / e.dual_scale, r.primal, e.complementarity / e.dual_scale});
    e.lambda = lambda;
    return e;
  };

  // λ is fitted by minimising the convex, piecewise quadratic
  //   φ(λ) = Σ_i h_i(r_i),  r = ∇f + ∂cᵀλ,
  // h_i(r) = r² for a free variable, and for one near a bound min(0, r)² (lower) or max(0, r)²
  // (upper): ν ≥ 0 takes the part of r its sign allows. Each pass minimises the current piece,
  // the least squares over the variables whose residual ν does not take (F), and a backtracking
  // line search on φ makes the step descend (a semi-smooth Newton method on a convex piecewise
  // quadratic; without it the roles can alternate on a weakly active bound). The least squares
  //   [ I    J_Fᵀ ] [ r_F ]   [ ∇f_F ]
  //   [ J_F  −δI  ] [ −λ  ] = [  0   ]
  // is solved as this augmented system (the normal equations J_F J_Fᵀ would be dense: θ's
  // columns touch every row). δ > 0 makes it quasi-definite, so LDLᵀ exists in any ordering; it
  // is raised if the factorisation fails. Every pass's (λ, ν(λ)) is a valid estimate, and the one
  // with the least error is kept.
  auto absorbed = [&](int i, double r_i) {  // ν takes r_i: h_i = 0
    if (activity[i] == Activity::kFixed) return true;
    return (r_i >= 0.0 && near(i, Activity::kLower)) || (r_i <= 0.0 && near(i, Activity::kUpper));
  };
  auto objective = [&](const Vector& residual) {
    double phi = 0.0;
    for (int i = 0; i < n; ++i)
      if (!absorbed(i, residual[i])) phi += residual[i] * residual[i];
    return phi;
  };
  Vector lambda = Vector::Zero(m), residual(n);
  std::vector<int> free_index(n);
  Estimate best;
  double phi = INFINITY;
  for (int pass = 0; pass <= options.max_active_set_passes; ++pass) {
    int n_free = 0;
    for (int i = 0; i < n; ++i) free_index[i] = activity[i] == Activity::kFree ? n_free++ : -1;
    const int size = n_free + m;
    Vector rhs = Vector::Zero(size);
    for (int i = 0; i < n; ++i)
      if (free_index[i] >= 0) rhs[free_index[i]] = gradient[i];
    Eigen::SimplicialLDLT<Sparse, Eigen::Lower> ldlt;
    Vector solution;
    for (double shift = 1e-12 * row_scale;; shift *= 100.0) {
      std::vector<Triplet> k_triplets;
      k_triplets.reserve(n_free + m + triplets.size());
      for (int i = 0; i < n_free; ++i) k_triplets.emplace_back(i, i, 1.0);
      for (int i = 0; i < m; ++i) k_triplets.emplace_back(n_free + i, n_free + i, -shift);
      for (const Triplet& t : triplets)
        if (free_index[t.col()] >= 0) k_triplets.emplace_back(n_free + t.row(), free_index[t.col()], t.value());
      Sparse K(size, size);
      K.setFromTriplets(k_triplets.begin(), k_triplets.end());
      ldlt.compute(K);
      if (ldlt.info() == Eigen::Success) {
        solution = ldlt.solve(rhs);
        // Refinement towards the unshifted system (δ = 0), with the shifted factors (as OSQP's
        // solution polishing does): each step takes δ's bias down by δ / σ_min(J_F J_Fᵀ).
        Sparse K_exact = Sparse(K.selfadjointView<Eigen::Lower>());
        for (int i = 0; i < m; ++i) K_exact.coeffRef(n_free + i, n_free + i) = 0.0;
        for (int refine = 0; refine < 5 && solution.allFinite(); ++refine) solution += ldlt.solve(rhs - K_exact * solution);
        if (solution.allFinite()) break;
      }
      if (shift > 1e-2 * row_scale) return NotComputed("the augmented least-squares system could not be factorised");
    }
    const Vector target = -solution.tail(m);
    // The first pass starts the iteration (its roles are the starting guess's); later ones
    // backtrack until φ does not increase.
    Vector trial_residual = gradient + J.transpose() * target;
    double trial_phi = objective(trial_residual);
    double step = 1.0;
    const Vector direction = target - lambda;
    while (pass > 0 && !(trial_phi <= phi) && step > 1e-10) {
      step *= 0.5;
      trial_residual = gradient + J.transpose() * (lambda + step * direction);
      trial_phi = objective(trial_residual);
    }
    if (pass > 0 && !(trial_phi <= phi)) break;  // no descent along the step: λ is φ's minimiser to round-off
    lambda += step * direction;
    residual = std::move(trial_residual);
    const bool stalled = pass > 0 && phi - trial_phi <= 1e-14 * phi;
    phi = trial_phi;
    Estimate estimate = evaluate(lambda, residual);
    if (estimate.error < best.error) best = std::move(estimate);
    // The next piece: the variables whose residual ν does not take at this λ.
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      if (activity[i] == Activity::kFixed) continue;
      const Activity role = !absorbed(i, residual[i]) ? Activity::kFree
                            : residual[i] >= 0.0 && near(i, Activity::kLower) ? Activity::kLower
                                                                                : Activity::kUpper;
      changed = changed || role != activity[i];
      activity[i] = role;
    }
    if ((!changed && step == 1.0) || stalled) break;  // at the minimiser of an unchanged piece, or no progress
  }

  r.dual = best.dual;
  r.complementarity = best.complementarity;
  r.dual_scale = best.dual_scale;
  r.error = best.error;
  r.active_bounds = best.active_bounds;
  r.multipliers = std::move(best.lambda);
  return r;
}

}  // namespace ocp
