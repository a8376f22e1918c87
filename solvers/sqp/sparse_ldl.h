// Sparse symmetric LDLᵀ with a fixed pattern: AMD ordering and the symbolic factorisation are
// computed once (SuiteSparse AMD + LDL); each Factor() is numeric only. LDL was chosen over
// CHOLMOD/UMFPACK/KLU because the SQP's KKT matrices are symmetric indefinite (quasi-definite
// after regularisation) and the signs of D give the inertia directly, which the SQP needs to
// decide how much to regularise; CHOLMOD's LDLᵀ hides D's signs behind supernodes, UMFPACK
// and KLU are unsymmetric LU and would throw the symmetry (and the inertia) away.
#pragma once

#include <vector>

#include "ocp/types.h"

namespace ocp {

class SparseLdl {
 public:
  // pattern: the full symmetric matrix in compressed columns (both triangles, sorted rows,
  // no duplicates), dimension n = col_start.size() - 1.
  SparseLdl(std::vector<int> col_start, std::vector<int> row_index);

  int size() const { return n_; }
  int nonzeros() const { return static_cast<int>(row_index_.size()); }
  // Numeric factorisation of the matrix with these values (in pattern order). Returns false
  // on a zero pivot.
  bool Factor(const std::vector<double>& values);
  // Number of negative and positive entries of D after the last successful Factor().
  int negative_pivots() const { return negative_; }
  int positive_pivots() const { return positive_; }
  // Solves A x = b in place.
  void Solve(Vector& b) const;

 private:
  int n_;
  std::vector<int> col_start_, row_index_;
  std::vector<int> Lp_, parent_, Lnz_, flag_, P_, Pinv_, Li_, pattern_;
  std::vector<double> Lx_, D_, Y_;
  mutable std::vector<double> work_;
  int negative_ = 0, positive_ = 0;
};

}  // namespace ocp
