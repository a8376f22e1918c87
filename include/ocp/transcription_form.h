// TranscriptionForm: the problem as a sparse NLP for direct (multiple-shooting-style)
// transcription solvers (Ipopt, the sparse SQP):
//
//   z = (x_0, u_0, x_1, u_1, ..., x_{T-1}, u_{T-1}, x_T, θ, s)   (interleaved by stage: banded)
//   min f(z) = Σ ℓ_t(x_t, u_t; θ) + Φ(x_T; θ)
//   s.t. c_0 = x_0 - x_0(θ) = 0,  c_{t+1} = x_{t+1} - F_t(x_t, u_t; θ) = 0,
//        c_T(x_T; θ) = 0 (if the problem has a terminal constraint),
//        g_t(x_t, u_t; θ) - s_t = 0 with slacks s_t ≤ 0 (path inequalities, last rows),
//        h(x_T; θ) - s_T = 0 with s_T ≤ 0 (terminal inequalities, the very last rows),
//        z_lo ≤ z ≤ z_hi.
// Inequalities become equalities with bounded slacks, so that both NLP solvers see only
// equality rows and variable bounds (Ipopt slacks inequality rows the same way internally; the
// SQP's interior-point QP takes the slack bounds like any other).
//
// The sparsity patterns of the constraint Jacobian and of the lower triangle of the exact
// Lagrangian Hessian σ∇²f + Σ λ_i ∇²c_i are fixed at construction; values are written in the
// same order as the pattern (Ipopt's two-phase convention). Holds scratch memory, so one
// TranscriptionForm per solver and thread; the Problem inside is shared and immutable.
#pragma once

#include <string>
#include <vector>

#include "ocp/problem.h"

namespace ocp {

class TranscriptionForm {
 public:
  explicit TranscriptionForm(Problem problem);
  const Problem& problem() const { return problem_; }

  int num_variables() const { return n_; }
  int num_constraints() const { return m_; }
  int jacobian_nonzeros() const { return static_cast<int>(jac_rows_.size()); }
  int hessian_nonzeros() const { return static_cast<int>(hess_rows_.size()); }
  int state_offset(int t) const { return t * (nx_ + nu_); }
  int control_offset(int t) const { return t * (nx_ + nu_) + nx_; }
  int theta_offset() const { return horizon_ * (nx_ + nu_) + nx_; }
  // Slacks of stage t's path inequalities start at slack_offset(t) (the stages' in order after θ);
  // t = T: the terminal inequalities' slacks (the last ones).
  int slack_offset(int t) const { return theta_offset() + np_ + path_start_[t]; }
  // First row of stage t's path inequalities (t = T: of the terminal inequalities).
  int path_row_offset(int t) const { return (horizon_ + 1) * nx_ + nc_ + path_start_[t]; }

  // Bounds on z: x_0 free (the constraint fixes it), x_1..x_T state bounds, u_t, θ bounds, s ≤ 0.
  void VariableBounds(Vector& lower, Vector& upper) const;
  // z from a trajectory; the slacks are s_t = min(g_t, 0), the feasible ones nearest to g_t.
  Vector Pack(const Matrix& X, const Matrix& U, const ConstVectorRef& theta) const;
  void Unpack(const ConstVectorRef& z, Matrix& X, Matrix& U, Vector& theta) const;
  // z from a rollout of U with θ (the same start a shooting solver gets); returns false if the
  // rollout is not finite.
  bool InitialGuess(const Matrix& U, const ConstVectorRef& theta, Vector& z) const;
  // The same from a state guess X (nx × (T+1); x_0 replaced by the initial state) instead of
  // the rollout; an empty X means the rollout. False if X has the wrong size or is not finite.
  bool InitialGuess(const Matrix& U, const ConstVectorRef& theta, const Matrix& X, Vector& z) const;

  double Objective(const double* z) const;
  void ObjectiveGradient(const double* z, double* gradient) const;
  void Constraints(const double* z, double* c) const;
  // Pattern of ∂c/∂z, 0-based (row, column) pairs, jacobian_nonzeros() of each.
  const std::vector<int>& jacobian_rows() const { return jac_rows_; }
  const std::vector<int>& jacobian_cols() const { return jac_cols_; }
  void JacobianValues(const double* z, double* values) const;
  // Pattern of the Lagrangian Hessian's lower triangle (row ≥ column).
  const std::vector<int>& hessian_rows() const { return hess_rows_; }
  const std::vector<int>& hessian_cols() const { return hess_cols_; }
  // Values of σ∇²f + Σ λ_i ∇²c_i at z in hessian pattern order. A stage whose dynamics have no
  // second derivatives (a black-box model, HasSecondDerivatives() false) contributes no
  // λ·∇²F term: the constrained Gauss-Newton Hessian on those stages.
  void HessianValues(const double* z, double sigma, const double* lambda, double* values) const;
  // True if some stage's defect Hessian is left out (see HessianValues).
  bool gauss_newton_hessian() const { return gauss_newton_hessian_; }
  // max |c_i(z)| over defects, terminal constraints and slacked path and terminal inequality rows.
  double MaxDefect(const double* z) const;

  // Words for entry i of z and for constraint row j, for messages: "control 'cart force [N]' at
  // stage 12", "theta 'pole mass [kg]'", "slack of path inequality 0 at stage 4"; "defect of
  // 'pole angle [rad]' at stage 5" (the row x_5 − F_4), "initial state 'x[0]'", "terminal
  // constraint 1", "path inequality 0 at stage 4", "terminal inequality 0".
  std::string DescribeVariable(int i) const;
  std::string DescribeConstraint(int j) const;

 private:
  void BuildPatterns();
  bool gauss_newton_hessian_ = false;
  Eigen::Map<const Vector> StateAt(const double* z, int t) const { return {z + state_offset(t), nx_}; }
  Eigen::Map<const Vector> ControlAt(const double* z, int t) const { return {z + control_offset(t), nu_}; }
  Eigen::Map<const Vector> Theta(const double* z) const { return {z + theta_offset(), np_}; }

  Problem problem_;
  int nx_, nu_, np_, horizon_, nc_, ng_, n_, m_;
  std::vector<int> path_start_;  // T + 2 entries: block t's rows are [path_start_[t], path_start_[t + 1]) (t = T: h)
  std::vector<int> jac_rows_, jac_cols_, hess_rows_, hess_cols_;
  // Scratch (sized once).
  mutable Vector f_, g_, lambda_;
  mutable Matrix J_, H_, H_cost_, X0_jac_, X0_hess_;
  mutable Vector theta_hessian_;  // accumulated θθ lower triangle
  mutable Vector constraint_value_, constraint_lambda_;
  mutable Matrix constraint_jacobian_, constraint_hessian_;
};

}  // namespace ocp
