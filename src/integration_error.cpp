#include "ocp/integration_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ocp {

IntegrationError ComputeIntegrationError(const Problem& problem, const Matrix& X, const Matrix& U,
                                         const ConstVectorRef& theta, int refinement) {
  IntegrationError result;
  result.error = std::numeric_limits<double>::quiet_NaN();
  const int T = problem.horizon(), nx = problem.nx();
  if (refinement < 2) {
    result.reason = "refinement must be >= 2, got " + std::to_string(refinement);
    return result;
  }
  if (X.rows() != nx || X.cols() != T + 1 || U.rows() != problem.nu() || U.cols() != T ||
      theta.size() != problem.np()) {
    result.reason = "the trajectory's sizes do not match the problem";
    return result;
  }
  if (!X.allFinite() || !U.allFinite() || !theta.allFinite()) {
    result.reason = "the trajectory is not finite";
    return result;
  }
  // Each state's range on the trajectory: the errors are relative to it (at least 1).
  const Vector scale = X.cwiseAbs().rowwise().maxCoeff().cwiseMax(1.0);
  Vector coarse(nx), fine(nx);
  double largest = 0.0;
  for (int t = 0; t < T; ++t) {
    const DynamicsModel& f = problem.dynamics(t);
    if (!f.EvaluateRefined(X.col(t), U.col(t), theta, refinement, fine)) {
      result.reason = "stage " + std::to_string(t) + "'s dynamics are not a discretised continuous model";
      return result;
    }
    f.Evaluate(X.col(t), U.col(t), theta, coarse);
    for (int i = 0; i < nx; ++i) {
      const double e = std::abs(fine[i] - coarse[i]) / scale[i];
      if (!(e <= largest)) {  // NaN too: a refined step that blows up is reported, not skipped
        largest = e;
        result.stage = t;
        result.state = i;
        if (std::isnan(e)) break;
      }
    }
    if (std::isnan(largest)) break;
  }
  result.computed = true;
  result.error = largest;
  return result;
}

}  // namespace ocp
