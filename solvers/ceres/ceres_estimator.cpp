#include "ceres_estimator.h"

#include <ceres/ceres.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include "ocp/timing.h"

namespace ocp {
namespace {

// W_w (x_{t+1} − F(x_t, u_t; θ)) on (x_t, x_{t+1}[, θ]).
class ProcessResidual final : public ceres::CostFunction {
 public:
  ProcessResidual(const DynamicsModel& f, Vector u, Vector weight)
      : f_(f), u_(std::move(u)), weight_(std::move(weight)), next_(f.nx()), jacobian_(f.nx(), f.nz()) {
    set_num_residuals(f.nx());
    mutable_parameter_block_sizes()->push_back(f.nx());
    mutable_parameter_block_sizes()->push_back(f.nx());
    if (f.np() > 0) mutable_parameter_block_sizes()->push_back(f.np());
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int n = f_.nx(), m = f_.nu(), q = f_.np();
    const Eigen::Map<const Vector> x(parameters[0], n), x_next(parameters[1], n), theta(q > 0 ? parameters[2] : nullptr, q);
    Eigen::Map<Vector> r(residuals, n);
    if (!jacobians) {
      f_.Evaluate(x, u_, theta, next_);
    } else {
      f_.Jacobian(x, u_, theta, next_, jacobian_);
    }
    r = weight_.asDiagonal() * (x_next - next_);
    if (!r.allFinite()) return false;  // Ceres shortens the step
    if (!jacobians) return true;
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    if (jacobians[0]) Eigen::Map<RowMajor>(jacobians[0], n, n) = -(weight_.asDiagonal() * jacobian_.leftCols(n));
    if (jacobians[1]) Eigen::Map<RowMajor>(jacobians[1], n, n) = weight_.asDiagonal();
    if (q > 0 && jacobians[2])
      Eigen::Map<RowMajor>(jacobians[2], n, q) = -(weight_.asDiagonal() * jacobian_.middleCols(n + m, q));
    return true;
  }

 private:
  const DynamicsModel& f_;
  Vector u_, weight_;
  mutable Vector next_;    // scratch: each block has its own instance, evaluated by one thread at a time
  mutable Matrix jacobian_;
};

// The same residual from values only, for ceres::DynamicNumericDiffCostFunction (central
// differences by Ceres): what a user with a black-box simulator and no derivatives writes.
struct ProcessValue {
  const DynamicsModel& f;
  Vector u, weight;
  bool operator()(double const* const* parameters, double* residuals) const {
    const int n = f.nx(), q = f.np();
    thread_local Vector next;
    next.resize(n);
    f.Evaluate(Eigen::Map<const Vector>(parameters[0], n), u, Eigen::Map<const Vector>(q > 0 ? parameters[2] : nullptr, q),
               next);
    Eigen::Map<Vector> r(residuals, n);
    r = weight.asDiagonal() * (Eigen::Map<const Vector>(parameters[1], n) - next);
    return r.allFinite();
  }
};

ceres::CostFunction* MakeProcessResidual(const DynamicsModel& f, const Vector& u, const Vector& weight,
                                         CeresEstimatorOptions::Jacobians jacobians) {
  if (jacobians == CeresEstimatorOptions::Jacobians::kModel) return new ProcessResidual(f, u, weight);
  auto* cost = new ceres::DynamicNumericDiffCostFunction<ProcessValue, ceres::CENTRAL>(new ProcessValue{f, u, weight});
  cost->AddParameterBlock(f.nx());
  cost->AddParameterBlock(f.nx());
  if (f.np() > 0) cost->AddParameterBlock(f.np());
  cost->SetNumResiduals(f.nx());
  return cost;
}

// W (target − E v) for a selection E of v's entries: measurements (E = S) and priors (E = I).
class LinearResidual final : public ceres::CostFunction {
 public:
  LinearResidual(int size, std::vector<int> selection, Vector target, Vector weight)
      : size_(size), S_(std::move(selection)), target_(std::move(target)), weight_(std::move(weight)) {
    set_num_residuals(static_cast<int>(S_.size()));
    mutable_parameter_block_sizes()->push_back(size);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int k = static_cast<int>(S_.size());
    for (int i = 0; i < k; ++i) residuals[i] = weight_[i] * (target_[i] - parameters[0][S_[i]]);
    if (jacobians && jacobians[0]) {
      std::fill(jacobians[0], jacobians[0] + k * size_, 0.0);
      for (int i = 0; i < k; ++i) jacobians[0][i * size_ + S_[i]] = -weight_[i];
    }
    return true;
  }

 private:
  int size_;
  std::vector<int> S_;
  Vector target_, weight_;
};

// Every measurement residual W_y (y_t − S x_t) of the rollout x_{t+1} = F_t(x_t, u_t; θ) from x_0,
// on (x_0, θ); Jacobian by forward sensitivities.
class ShootingResidual final : public ceres::CostFunction {
 public:
  explicit ShootingResidual(const LeastSquaresForm& form) : form_(form) {
    int measured = 0;
    for (int t = 0; t <= form.horizon(); ++t) measured += form.measured(t);
    set_num_residuals(measured * form.ny());
    mutable_parameter_block_sizes()->push_back(form.nx());
    if (form.np() > 0) mutable_parameter_block_sizes()->push_back(form.np());
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const EstimationWindow& w = form_.window();
    const int n = form_.nx(), m = form_.nu(), q = form_.np(), H = form_.horizon(), ny = form_.ny();
    Vector x = Eigen::Map<const Vector>(parameters[0], n), next(n);
    const Vector theta = q > 0 ? Vector(Eigen::Map<const Vector>(parameters[1], q)) : Vector(0);
    const bool want = jacobians != nullptr;
    Matrix Sx = Matrix::Identity(n, n), Sp = Matrix::Zero(n, q), J(n, n + m + q);
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    int row = 0;
    for (int t = 0;; ++t) {
      if (form_.measured(t)) {
        for (int k = 0; k < ny; ++k) {
          const int i = form_.selection()[k];
          const double wk = w.measurement_weight[k];
          residuals[row + k] = wk * (w.measurements(k, t) - x[i]);
          if (want && jacobians[0]) Eigen::Map<RowMajor>(jacobians[0], num_residuals(), n).row(row + k) = -wk * Sx.row(i);
          if (want && q > 0 && jacobians[1])
            Eigen::Map<RowMajor>(jacobians[1], num_residuals(), q).row(row + k) = -wk * Sp.row(i);
        }
        row += ny;
      }
      if (t == H) break;
      if (want) {
        w.dynamics[t]->Jacobian(x, w.controls.col(t), theta, next, J);
        Sp = J.leftCols(n) * Sp + J.middleCols(n + m, q);
        Sx = J.leftCols(n) * Sx;
      } else {
        w.dynamics[t]->Evaluate(x, w.controls.col(t), theta, next);
      }
      x = next;
      if (!x.allFinite()) return false;
    }
    return true;
  }

 private:
  const LeastSquaresForm& form_;
};

// R (θ − θ̄): a prior with correlations (EstimationWindow::theta_prior_root).
class RootPriorResidual final : public ceres::CostFunction {
 public:
  RootPriorResidual(Matrix root, Vector target) : root_(std::move(root)), target_(std::move(target)) {
    set_num_residuals(static_cast<int>(root_.rows()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(root_.cols()));
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int n = static_cast<int>(root_.cols());
    for (int i = 0; i < n; ++i) {
      residuals[i] = 0.0;
      for (int j = 0; j < n; ++j) residuals[i] += root_(i, j) * (parameters[0][j] - target_[j]);
    }
    if (jacobians && jacobians[0])
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) jacobians[0][i * n + j] = root_(i, j);
    return true;
  }

 private:
  Matrix root_;
  Vector target_;
};

std::vector<int> Iota(int n) {
  std::vector<int> v(n);
  for (int i = 0; i < n; ++i) v[i] = i;
  return v;
}

}  // namespace

bool CeresEstimatorOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  for (double t : {function_tolerance, gradient_tolerance, parameter_tolerance})
    if (!(t >= 0.0 && std::isfinite(t))) return fail("function, gradient and parameter tolerances must be finite and >= 0");
  if (!(stationarity_tolerance > 0.0 && std::isfinite(stationarity_tolerance)))
    return fail("stationarity_tolerance must be finite and > 0");
  if (!(zero_residual_tolerance >= 0.0 && zero_residual_tolerance < 1.0))
    return fail("zero_residual_tolerance must lie in [0, 1)");
  ceres::LinearSolverType type;
  std::string upper = linear_solver;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (!ceres::StringToLinearSolverType(upper, &type)) return fail("unknown linear_solver '" + linear_solver + "'");
  if (threads < 1) return fail("threads must be >= 1");
  if (jacobians == Jacobians::kNumericDiff && formulation == Formulation::kSingleShooting)
    return fail("jacobians = numeric_diff is for the full-state formulation (single shooting uses sensitivities)");
  return true;
}

CeresEstimator::CeresEstimator(LeastSquaresForm form, CeresEstimatorOptions options)
    : form_(std::move(form)), options_(std::move(options)) {}

SolveReport CeresEstimator::Solve() const { return Solve(form_.StartStates(), form_.window().theta_guess); }

namespace {
// The first-order measure at a stop: the share of the residual r that the Gauss-Newton step on
// the parameters free to move could still remove, ‖J_F δ‖ / ‖r‖ with δ = argmin ‖J_F δ + r‖
// (the sine of the angle between r and the range of J_F complements it: 0 at a stationary point).
// Its square is the decrease the Gauss-Newton model predicts, relative to the cost. Free: not in
// a constant block, and not on a bound with the gradient pushing it outward. Invariant under
// scaling of the parameters and of the residuals; MINPACK's per-column cosine |J_jᵀ r| / (‖J_j‖
// ‖r‖), used before, is not invariant under weighting one residual block against another: on
// gas_oil a process weight of 1e8 inflated every ‖J_j‖, and a stop 2300 × above the optimum
// passed it (cosine 7e-7). 0 at a zero residual; NaN if it cannot be computed.
constexpr int kActiveSetRounds = 5;  // each round fixes the bound-held set anew (HeldByBounds)

double GaussNewtonResidualRatio(ceres::Problem& problem) {
  ceres::Problem::EvaluateOptions options;
  problem.GetParameterBlocks(&options.parameter_blocks);
  double cost = 0.0;
  std::vector<double> residuals, gradient;
  ceres::CRSMatrix jacobian;
  if (!problem.Evaluate(options, &cost, &residuals, &gradient, &jacobian)) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Map<const Eigen::VectorXd> r(residuals.data(), static_cast<Eigen::Index>(residuals.size()));
  const double r_norm = r.norm();
  if (!std::isfinite(r_norm)) return std::numeric_limits<double>::quiet_NaN();
  if (r_norm == 0.0) return 0.0;
  std::vector<int> free_column(gradient.size(), -1);
  int n_free = 0, j = 0;
  for (double* block : options.parameter_blocks) {
    // A block with a manifold (x_0 with known components) has its tangent size of entries here,
    // and no bounds.
    const int size = problem.ParameterBlockTangentSize(block);
    const bool bounded = size == problem.ParameterBlockSize(block);
    for (int i = 0; i < size; ++i, ++j) {
      const double g = gradient[j];
      if (!std::isfinite(g)) return std::numeric_limits<double>::quiet_NaN();
      if (problem.IsParameterBlockConstant(block)) continue;
      // Descent moves along -g: held by a lower bound when g > 0, by an upper one when g < 0.
      if (bounded && g > 0.0 && block[i] <= problem.GetParameterLowerBound(block, i)) continue;
      if (bounded && g < 0.0 && block[i] >= problem.GetParameterUpperBound(block, i)) continue;
      free_column[j] = n_free++;
    }
  }
  if (n_free == 0) return 0.0;
  std::vector<Eigen::Triplet<double>> triplets;
  for (int row = 0; row < jacobian.num_rows; ++row)
    for (int k = jacobian.rows[row]; k < jacobian.rows[row + 1]; ++k) {
      if (!std::isfinite(jacobian.values[k])) return std::numeric_limits<double>::quiet_NaN();
      if (free_column[jacobian.cols[k]] >= 0) triplets.emplace_back(row, free_column[jacobian.cols[k]], jacobian.values[k]);
    }
  // The least squares as the quasi-definite augmented system (accurate where JᵀJ would square
  // a stiff window's condition number of 1e8; a sparse LDLᵀ, where a sparse QR took seconds on
  // the quadrotor window): with s = r + J δ and y = −δ,
  //   [ I    J  ] [ s ]   [ r ]
  //   [ Jᵀ  −εI ] [ y ] = [ 0 ],   ε = 1e-12 · max(1, max ‖J_j‖²), refined toward ε = 0;
  // then J δ = s − r.
  const int m = jacobian.num_rows, size = m + n_free;
  std::vector<Eigen::Triplet<double>> k_triplets;
  k_triplets.reserve(size + triplets.size());
  std::vector<double> column_norm2(n_free, 0.0);
  for (const auto& t : triplets) column_norm2[t.col()] += t.value() * t.value();
  double scale = 1.0;
  for (double v : column_norm2) scale = std::max(scale, v);
  const double shift = 1e-12 * scale;
  for (int i = 0; i < m; ++i) k_triplets.emplace_back(i, i, 1.0);
  for (int i = 0; i < n_free; ++i) k_triplets.emplace_back(m + i, m + i, -shift);
  for (const auto& t : triplets) k_triplets.emplace_back(m + t.col(), t.row(), t.value());  // lower triangle: Jᵀ
  Eigen::SparseMatrix<double> K(size, size);
  K.setFromTriplets(k_triplets.begin(), k_triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt(K);
  if (ldlt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(size);
  rhs.head(m) = r;
  Eigen::VectorXd solution = ldlt.solve(rhs);
  Eigen::SparseMatrix<double> K_exact = Eigen::SparseMatrix<double>(K.selfadjointView<Eigen::Lower>());
  for (int i = 0; i < n_free; ++i) K_exact.coeffRef(m + i, m + i) = 0.0;
  for (int refine = 0; refine < 3 && solution.allFinite(); ++refine) solution += ldlt.solve(rhs - K_exact * solution);
  if (!solution.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  return (solution.head(m) - r).norm() / r_norm;
}

// The components of a bounded block that a bound holds: on the bound, with the gradient of
// the cost pointing out of the box (descent moves along −g).
std::vector<int> HeldByBounds(ceres::Problem& problem, double* block) {
  ceres::Problem::EvaluateOptions options;
  options.parameter_blocks = {block};  // the other blocks are held at their values
  double cost = 0.0;
  std::vector<double> gradient;
  std::vector<int> held;
  if (!problem.Evaluate(options, &cost, nullptr, &gradient, nullptr)) return held;
  for (int i = 0; i < static_cast<int>(gradient.size()); ++i)
    if ((gradient[i] > 0.0 && block[i] <= problem.GetParameterLowerBound(block, i)) ||
        (gradient[i] < 0.0 && block[i] >= problem.GetParameterUpperBound(block, i)))
      held.push_back(i);
  return held;
}
}  // namespace

namespace {
// The residual blocks of the window on the parameter blocks X's columns (x_0 alone for single
// shooting) and θ, which the problem must already hold (with their bounds).
void AddWindowResiduals(const LeastSquaresForm& form, const CeresEstimatorOptions& options, bool shooting, Matrix& X,
                        Vector& theta, ceres::Problem& problem) {
  const EstimationWindow& w = form.window();
  const int H = form.horizon(), nx = form.nx(), np = form.np();
  if (shooting) {
    // Only x_0 and θ are unknown: the other states follow the rollout (set after the solve).
    if (np > 0)
      problem.AddResidualBlock(new ShootingResidual(form), nullptr, X.col(0).data(), theta.data());
    else
      problem.AddResidualBlock(new ShootingResidual(form), nullptr, X.col(0).data());
  } else {
    for (int t = 0; t <= H; ++t) {
      if (form.measured(t))
        problem.AddResidualBlock(new LinearResidual(nx, form.selection(), w.measurements.col(t), w.measurement_weight),
                                 nullptr, X.col(t).data());
      if (t < H) {
        ceres::CostFunction* process =
            MakeProcessResidual(*w.dynamics[t], w.controls.col(t), w.process_weight, options.jacobians);
        if (np > 0)
          problem.AddResidualBlock(process, nullptr, X.col(t).data(), X.col(t + 1).data(), theta.data());
        else
          problem.AddResidualBlock(process, nullptr, X.col(t).data(), X.col(t + 1).data());
      }
    }
  }
  if ((w.arrival_weight.array() > 0.0).any())
    problem.AddResidualBlock(new LinearResidual(nx, Iota(nx), w.arrival_state, w.arrival_weight), nullptr, X.col(0).data());
  if (np > 0 && (w.theta_prior_weight.array() > 0.0).any())
    problem.AddResidualBlock(new LinearResidual(np, Iota(np), w.theta_prior, w.theta_prior_weight), nullptr, theta.data());
  if (np > 0 && w.theta_prior_root.size())
    problem.AddResidualBlock(new RootPriorResidual(w.theta_prior_root, w.theta_prior), nullptr, theta.data());
}
}  // namespace


SolveReport CeresEstimator::Solve(const Matrix& states, const Vector& theta_start) const {
  SolveReport report = SolveUnchecked(states, theta_start);
  ApplyStatusRule(&report);  // solve_report.h: one rule for every solver's status
  return report;
}

SolveReport CeresEstimator::SolveUnchecked(const Matrix& states, const Vector& theta_start) const {
  const Clock::time_point start = Clock::now();
  SolveReport report;
  report.solver = options_.formulation == CeresEstimatorOptions::Formulation::kSingleShooting ? "ceres-shooting" : "ceres";
  report.derivative_source = DerivativeSourceName(form_.window().dynamics[0]->derivative_source());
  std::string why;
  if (!options_.IsValid(&why)) {
    report.status = SolveStatus::kInvalidOptions;
    report.reason = why;
    return report;
  }
  const EstimationWindow& w = form_.window();
  const int H = form_.horizon(), nx = form_.nx(), np = form_.np();
  if (states.rows() != nx || states.cols() != H + 1 || theta_start.size() != np || !states.allFinite() ||
      !theta_start.allFinite()) {
    report.status = SolveStatus::kInvalidProblem;
    report.reason = "initial guess: states must be finite nx x (H + 1), theta finite of size np";
    return report;
  }
  Matrix X = states;
  Vector theta = theta_start;
  if (w.theta_bounds.size()) theta = theta.cwiseMax(w.theta_bounds.lower).cwiseMin(w.theta_bounds.upper);
  report.initial_cost = form_.Objective(X, theta);

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  const bool shooting = options_.formulation == CeresEstimatorOptions::Formulation::kSingleShooting;
  for (int t = 0; t <= (shooting ? 0 : H); ++t) problem.AddParameterBlock(X.col(t).data(), nx);
  if (np > 0) {
    problem.AddParameterBlock(theta.data(), np);
    if (w.theta_bounds.size())
      for (int i = 0; i < np; ++i) {
        if (std::isfinite(w.theta_bounds.lower[i])) problem.SetParameterLowerBound(theta.data(), i, w.theta_bounds.lower[i]);
        if (std::isfinite(w.theta_bounds.upper[i])) problem.SetParameterUpperBound(theta.data(), i, w.theta_bounds.upper[i]);
      }
  }
  AddWindowResiduals(form_, options_, shooting, X, theta, problem);
  // Known components of x_0 are held at their values (StartStates has set them; a warm start
  // given here may not have).
  if (!w.known_initial_states.empty()) {
    for (int i : w.known_initial_states) X(i, 0) = w.x0_guess[i];
    if (static_cast<int>(w.known_initial_states.size()) == nx)
      problem.SetParameterBlockConstant(X.col(0).data());
    else
      problem.SetManifold(X.col(0).data(), new ceres::SubsetManifold(nx, w.known_initial_states));
  }

  ceres::Solver::Options o;
  std::string upper = options_.linear_solver;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  ceres::StringToLinearSolverType(upper, &o.linear_solver_type);
  o.max_num_iterations = options_.max_iterations;
  o.function_tolerance = options_.function_tolerance;
  o.gradient_tolerance = options_.gradient_tolerance;
  o.parameter_tolerance = options_.parameter_tolerance;
  o.num_threads = options_.threads;
  o.minimizer_progress_to_stdout = options_.verbose;
  o.logging_type = options_.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  const double initial_cost = summary.initial_cost;
  double evaluation_s = 0.0, linear_solver_s = 0.0;
  int evaluations = 0;
  auto record = [&](const ceres::Solver::Summary& s) {
    const int first = report.history.empty() ? 0 : report.history.back().iteration + 1;
    for (size_t k = report.history.empty() ? 0 : 1; k < s.iterations.size(); ++k) {  // each round repeats its start
      const auto& it = s.iterations[k];
      report.history.push_back({first + it.iteration - (report.history.empty() ? 0 : 1), it.cumulative_time_in_seconds,
                                it.cost, 0.0, it.gradient_max_norm, it.step_is_successful ? 1.0 : 0.0,
                                1.0 / std::max(it.trust_region_radius, 1e-300)});
    }
    evaluation_s += s.residual_evaluation_time_in_seconds + s.jacobian_evaluation_time_in_seconds;
    linear_solver_s += s.linear_solver_time_in_seconds;
    evaluations += s.num_residual_evaluations;
  };
  record(summary);
  // Now, while the parameter blocks still point into X and θ (single shooting replaces X below).
  auto stopped_on_step_or_cost = [](const ceres::Solver::Summary& s) {
    return s.termination_type == ceres::CONVERGENCE && s.message.find("Gradient tolerance") == std::string::npos;
  };
  double gauss_newton_ratio = stopped_on_step_or_cost(summary) ? GaussNewtonResidualRatio(problem) : 0.0;
  // Ceres keeps bounds by projecting its steps. When the step points through a bound the
  // projection can shrink it to nothing, and Ceres stops on the parameter tolerance away from
  // the minimum (a pendulum fit with its damping on the bound stalled at twice the optimal
  // cost). Then the θ components the bounds hold (on a bound, gradient pointing out) are fixed
  // and the rest solved again: an active-set outer loop, whose set is rebuilt every round, so a
  // component whose gradient turns inward is released.
  std::vector<int> held;
  int most_held = 0;  // for the reason
  for (int round = 0; round < kActiveSetRounds && np > 0 && w.theta_bounds.size() &&
                      summary.termination_type == ceres::CONVERGENCE && !(gauss_newton_ratio <= options_.stationarity_tolerance);
       ++round) {
    const std::vector<int> now_held = HeldByBounds(problem, theta.data());
    if (now_held == held) break;  // the same set (none, at first) again: nothing new to try
    // An empty set after a held round releases every component: one more solve, all free (the
    // gradient of a component fixed at 0 turned inward once the others had moved: gas_oil).
    held = now_held;
    most_held = std::max(most_held, static_cast<int>(held.size()));
    if (static_cast<int>(held.size()) == np)
      problem.SetParameterBlockConstant(theta.data());
    else if (!held.empty())
      problem.SetManifold(theta.data(), new ceres::SubsetManifold(np, held));
    ceres::Solve(o, &problem, &summary);
    problem.SetParameterBlockVariable(theta.data());
    problem.SetManifold(theta.data(), nullptr);
    record(summary);
    gauss_newton_ratio = summary.termination_type == ceres::CONVERGENCE ? GaussNewtonResidualRatio(problem) : gauss_newton_ratio;
  }
  const bool checked_for_stationarity = stopped_on_step_or_cost(summary) || !held.empty();

  report.iterations = report.history.empty() ? 0 : report.history.back().iteration;
  report.function_evaluations = evaluations;
  switch (summary.termination_type) {
    case ceres::CONVERGENCE: report.status = SolveStatus::kConverged; break;
    case ceres::NO_CONVERGENCE: report.status = SolveStatus::kMaxIterations; break;
    case ceres::USER_SUCCESS: report.status = SolveStatus::kConverged; break;
    default: report.status = SolveStatus::kNumericalFailure; break;
  }
  report.reason = "Ceres: " + summary.message;
  if (most_held > 0)
    report.reason += " (after fixing up to " + std::to_string(most_held) + " theta component(s) on their bounds" +
                     (held.empty() ? ", then none" : "") + ")";
  report.cost = summary.final_cost;
  if (shooting) X = form_.Rollout(X.col(0), theta);
  report.states = X;
  report.theta.resize(np + nx);
  report.theta << theta, X.col(0);
  report.controls.resize(nx, H);
  Vector next(nx);
  for (int t = 0; t < H; ++t) {
    w.dynamics[t]->Evaluate(X.col(t), w.controls.col(t), theta, next);
    report.controls.col(t) = X.col(t + 1) - next;
  }
  report.stationarity = summary.iterations.empty() ? NAN : summary.iterations.back().gradient_max_norm;
  // Ceres' CONVERGENCE also covers a step or cost change below tolerance, which a stalled
  // iteration reaches away from a minimum (from a far guess Ceres stopped at gradient 2.4):
  // such a stop is converged only if the Gauss-Newton test above holds there too, or if the fit
  // is a zero-residual one (where the angle between round-off residuals and J means nothing).
  if (report.status == SolveStatus::kConverged && checked_for_stationarity) {
    const double zero_residual = options_.zero_residual_tolerance * options_.zero_residual_tolerance *
                                 std::max(1.0, initial_cost);  // costs are ½‖r‖²
    if (!(gauss_newton_ratio <= options_.stationarity_tolerance) && !(summary.final_cost <= zero_residual)) {
      report.status = SolveStatus::kNumericalFailure;
      char text[200];
      std::snprintf(text, sizeof text,
                    " (stopped away from a minimum: the Gauss-Newton step would remove |J d| / |r| = %.3g > "
                    "stationarity_tolerance = %.3g of the residual, and |r| is not a zero residual)",
                    gauss_newton_ratio, options_.stationarity_tolerance);
      report.reason += text;
    }
  }
  if (w.theta_bounds.size())
    report.max_bound_violation = w.theta_bounds.Violation(theta);
  report.timing.derivatives_s = evaluation_s;
  report.timing.backward_s = linear_solver_s;
  report.timing.total_s = SecondsSince(start);
  return report;
}

}  // namespace ocp
