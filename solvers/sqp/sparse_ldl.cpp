#include "sparse_ldl.h"

#include <amd.h>
extern "C" {  // Debian's ldl.h has no C++ guards
#include <ldl.h>
}

#include <stdexcept>

namespace ocp {

SparseLdl::SparseLdl(std::vector<int> col_start, std::vector<int> row_index)
    : n_(static_cast<int>(col_start.size()) - 1), col_start_(std::move(col_start)), row_index_(std::move(row_index)) {
  Lp_.resize(n_ + 1);
  parent_.resize(n_);
  Lnz_.resize(n_);
  flag_.resize(n_);
  P_.resize(n_);
  Pinv_.resize(n_);
  pattern_.resize(n_);
  D_.resize(n_);
  Y_.resize(n_);
  work_.resize(n_);
  double control[AMD_CONTROL], info[AMD_INFO];
  amd_defaults(control);
  const int status = amd_order(n_, col_start_.data(), row_index_.data(), P_.data(), control, info);
  if (status != AMD_OK && status != AMD_OK_BUT_JUMBLED) throw std::runtime_error("SparseLdl: AMD ordering failed");
  ldl_symbolic(n_, col_start_.data(), row_index_.data(), Lp_.data(), parent_.data(), Lnz_.data(), flag_.data(),
               P_.data(), Pinv_.data());
  Li_.resize(std::max(1, Lp_[n_]));
  Lx_.resize(std::max(1, Lp_[n_]));
}

bool SparseLdl::Factor(const std::vector<double>& values) {
  const int done = ldl_numeric(n_, col_start_.data(), row_index_.data(), const_cast<double*>(values.data()), Lp_.data(),
                               parent_.data(), Lnz_.data(), Li_.data(), Lx_.data(), D_.data(), Y_.data(),
                               pattern_.data(), flag_.data(), P_.data(), Pinv_.data());
  if (done != n_) return false;
  negative_ = positive_ = 0;
  for (double d : D_) (d < 0.0 ? negative_ : positive_)++;
  return true;
}

void SparseLdl::Solve(Vector& b) const {
  ldl_perm(n_, work_.data(), b.data(), const_cast<int*>(P_.data()));
  ldl_lsolve(n_, work_.data(), const_cast<int*>(Lp_.data()), const_cast<int*>(Li_.data()),
             const_cast<double*>(Lx_.data()));
  ldl_dsolve(n_, work_.data(), const_cast<double*>(D_.data()));
  ldl_ltsolve(n_, work_.data(), const_cast<int*>(Lp_.data()), const_cast<int*>(Li_.data()),
              const_cast<double*>(Lx_.data()));
  ldl_permt(n_, b.data(), work_.data(), const_cast<int*>(P_.data()));
}

}  // namespace ocp
