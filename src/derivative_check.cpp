#include "ocp/derivative_check.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace ocp {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// Scaled max-abs error and the location of its largest entry.
double ScaledError(const Matrix& a, const Matrix& b, Eigen::Index* row, Eigen::Index* col) {
  *row = *col = 0;
  if (a.size() == 0) return 0.0;
  const double scale = std::max(1.0, b.cwiseAbs().maxCoeff());
  return (a - b).cwiseAbs().maxCoeff(row, col) / scale;
}

// A dynamics model may have first derivatives only (a physics engine's); constraints have both.
bool HasSecondOrder(const DynamicsModel& model) { return model.HasSecondDerivatives(); }
bool HasSecondOrder(const ConstraintModel&) { return true; }

template <class T>
std::shared_ptr<const T> NonOwning(const T& model) {
  return std::shared_ptr<const T>(&model, [](const T*) {});
}

}  // namespace

FiniteDifferenceOptions ParameterScaledSteps(int n_state_control, const ConstVectorRef& theta) {
  FiniteDifferenceOptions options;
  options.typical_magnitude = Vector::Ones(n_state_control + theta.size());
  for (Eigen::Index i = 0; i < theta.size(); ++i)  // a θ of 0 (a rate started on its bound) has no size of its own
    options.typical_magnitude[n_state_control + i] = theta[i] != 0.0 ? std::abs(theta[i]) : 1.0;
  return options;
}

std::string DerivativeCheckResult::Summary() const {
  Eigen::Index r1, c1, r2, c2;
  ScaledError(model_first, reference_first, &r1, &c1);
  ScaledError(model_second, reference_second, &r2, &c2);
  std::ostringstream os;
  os << "first-order error " << first_order_error << " (worst at " << r1 << "," << c1 << "), ";
  if (second_order_checked) {
    os << "second-order error " << second_order_error << " (worst at " << r2 << "," << c2 << ")";
  } else {
    os << "no second derivatives (the model has first derivatives only)";
  }
  return os.str();
}

namespace {

// Compares Jacobian and WeightedHessian of a vector-valued model (dynamics or constraint) with
// those of its finite-difference wrapper.
template <class Model>
DerivativeCheckResult CheckVectorFunction(const Model& model, const Model& reference, int n_out,
                                          const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                          const ConstVectorRef& lambda) {
  const int nz = model.nz();
  DerivativeCheckResult r;
  Vector f(n_out);
  r.model_first.resize(n_out, nz);
  r.reference_first.resize(n_out, nz);
  model.Jacobian(x, u, p, f, r.model_first);
  reference.Jacobian(x, u, p, f, r.reference_first);
  r.second_order_checked = HasSecondOrder(model);
  if (r.second_order_checked) {
    r.model_second.resize(nz, nz);
    r.reference_second.resize(nz, nz);
    model.WeightedHessian(x, u, p, lambda, r.model_second);
    reference.WeightedHessian(x, u, p, lambda, r.reference_second);
  }
  Eigen::Index i, j;
  r.first_order_error = ScaledError(r.model_first, r.reference_first, &i, &j);
  r.second_order_error = ScaledError(r.model_second, r.reference_second, &i, &j);
  return r;
}

}  // namespace

DerivativeCheckResult CheckDynamicsDerivatives(const DynamicsModel& model, const ConstVectorRef& x,
                                               const ConstVectorRef& u, const ConstVectorRef& p,
                                               const ConstVectorRef& lambda, const FiniteDifferenceOptions& options) {
  return CheckVectorFunction<DynamicsModel>(model, FiniteDifferenceDynamics(NonOwning(model), options), model.nx(), x,
                                            u, p, lambda);
}

DerivativeCheckResult CheckConstraintDerivatives(const ConstraintModel& constraint, const ConstVectorRef& x,
                                                 const ConstVectorRef& u, const ConstVectorRef& p,
                                                 const ConstVectorRef& lambda, const FiniteDifferenceOptions& options) {
  return CheckVectorFunction<ConstraintModel>(constraint, FiniteDifferenceConstraint(NonOwning(constraint), options),
                                              constraint.nc(), x, u, p, lambda);
}

DerivativeCheckResult CheckCostDerivatives(const CostModel& cost, const ConstVectorRef& x, const ConstVectorRef& u,
                                           const ConstVectorRef& p, const FiniteDifferenceOptions& options) {
  const FiniteDifferenceCost reference(NonOwning(cost), options);
  const int nx = cost.nx(), nu = cost.nu(), nz = cost.nz();
  DerivativeCheckResult r;
  Vector g(nz), g_ref(nz), g_plus(nz), g_minus(nz);
  r.model_second.resize(nz, nz);
  r.reference_second.resize(nz, nz);
  cost.GradientAndHessian(x, u, p, g, r.model_second);
  reference.Gradient(x, u, p, g_ref);
  // The Hessian's reference: central differences of the model's own first-order path (Gradient,
  // checked just above against differences of values). Second differences of values lose every
  // digit where |ℓ| is large (a landing 1.4 km from its pad: ℓ ~ 1e8).
  const double relative = options.relative_step > 0.0 ? options.relative_step : std::cbrt(kEpsilon);
  Vector z(nz);
  z << x, u, p;
  for (int j = 0; j < nz; ++j) {
    const double typical = options.typical_magnitude.size() > j ? options.typical_magnitude[j] : 1.0;
    const double h = relative * std::max(typical, std::abs(z[j]));
    Vector zp = z, zm = z;
    zp[j] += h;
    zm[j] -= h;
    cost.Gradient(zp.head(nx), zp.segment(nx, nu), zp.tail(p.size()), g_plus);
    cost.Gradient(zm.head(nx), zm.segment(nx, nu), zm.tail(p.size()), g_minus);
    r.reference_second.col(j) = (g_plus - g_minus) / (2.0 * h);
  }
  r.model_first = g.transpose();
  r.reference_first = g_ref.transpose();
  Eigen::Index i, j;
  r.first_order_error = ScaledError(r.model_first, r.reference_first, &i, &j);
  r.second_order_error = ScaledError(r.model_second, r.reference_second, &i, &j);
  return r;
}

}  // namespace ocp
