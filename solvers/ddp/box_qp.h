// Box-constrained QP  min ½ xᵀ H x + gᵀ x  s.t.  lower ≤ x ≤ upper, by projected Newton
// (Bertsekas 1982; as used for control-limited DDP by Tassa, Mansard & Todorov, ICRA 2014).
// Used for the control step in PDDP's backward pass and for the parameter step at t = 0.
#pragma once

#include <Eigen/Cholesky>
#include <vector>

#include "ocp/types.h"

namespace ocp {

class BoxQp {
 public:
  struct Options {
    int max_iterations = 100;     // projected-Newton iterations
    double gradient_tolerance = 1e-12;  // stop when the free gradient's ∞-norm is below this
    double armijo = 0.1;          // sufficient-decrease constant of the projected line search
    double backtracking = 0.5;    // step reduction factor of the line search
    double min_step = 1e-16;      // give up the line search below this step
  };

  BoxQp() = default;
  explicit BoxQp(Options options) : options_(options) {}

  // Solves the QP with x as warm start (projected first); returns false if H restricted to the
  // free set is not positive definite. On success x is the minimiser, free_indices() the
  // components not at an active bound, and free_factor() the Cholesky factor of H_ff.
  bool Solve(const Eigen::Ref<const Matrix>& H, const ConstVectorRef& g, const ConstVectorRef& lower, const ConstVectorRef& upper, Vector& x);

  const std::vector<int>& free_indices() const { return free_; }
  const Eigen::LLT<Matrix>& free_factor() const { return llt_by_size_[free_.size()]; }
  // True if every component is free (no bound active), so free_factor() factors all of H.
  bool all_free() const { return static_cast<Eigen::Index>(free_.size()) == n_; }
  int iterations() const { return iterations_; }

 private:
  // Sizes the scratch for n unknowns; allocates only when n grows.
  void Reserve(Eigen::Index n);
  void UpdateFreeSet(const Eigen::Ref<const Matrix>& H, const ConstVectorRef& g, const ConstVectorRef& lower, const ConstVectorRef& upper, const ConstVectorRef& x);
  bool FactorFree(const Eigen::Ref<const Matrix>& H);
  double Objective(const Eigen::Ref<const Matrix>& H, const ConstVectorRef& g, const ConstVectorRef& x);
  Options options_;
  std::vector<int> free_;
  // One factorisation and one reduced matrix per free-set size, so that a changing active set
  // does not reallocate inside a solver iteration.
  std::vector<Eigen::LLT<Matrix>> llt_by_size_;
  std::vector<Matrix> H_by_size_;
  Vector grad_, step_, trial_, rhs_, Hx_;
  Eigen::Index capacity_ = -1;
  Eigen::Index n_ = 0;
  int iterations_ = 0;
};

}  // namespace ocp
