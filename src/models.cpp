// Constructors of the model interfaces: dimensions are checked once, here.
#include <string>

#include "ocp/constraint_model.h"
#include "ocp/cost_model.h"
#include "ocp/dynamics_model.h"
#include "ocp/initial_state_model.h"

namespace ocp {
namespace {
void CheckDimension(const char* model, const char* name, int value, int minimum) {
  if (value < minimum) {
    throw InvalidProblemError(std::string(model) + "." + name,
                              "dimension must be >= " + std::to_string(minimum) + ", got " +
                                  std::to_string(value));
  }
}
}  // namespace

std::string DerivativeSourceName(DerivativeSource source) {
  switch (source) {
    case DerivativeSource::kAutomatic: return "automatic";
    case DerivativeSource::kFiniteDifference: return "finite-difference";
    case DerivativeSource::kAnalytic: return "analytic";
  }
  return "unknown";
}

DynamicsModel::DynamicsModel(int nx, int nu, int np) : nx_(nx), nu_(nu), np_(np) {
  CheckDimension("dynamics", "nx", nx, 1);
  CheckDimension("dynamics", "nu", nu, 0);
  CheckDimension("dynamics", "np", np, 0);
}

void DynamicsModel::SecondOrderDerivatives(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                           VectorRef x_next, MatrixRef jacobian, MatrixRef hessians) const {
  Jacobian(x, u, p, x_next, jacobian);
  thread_local Vector unit;  // reused: no allocation after the first call on a thread
  unit.setZero(nx_);
  for (int i = 0; i < nx_; ++i) {
    unit[i] = 1.0;
    WeightedHessian(x, u, p, unit, hessians.middleRows(static_cast<Eigen::Index>(i) * nz(), nz()));
    unit[i] = 0.0;
  }
}

namespace {
// Per-thread scratch for the default ...WrtStateControl members (sized once per thread and shape).
struct Scratch {
  Vector vector;
  Matrix jacobian, hessian;
};
Scratch& ThreadScratch() {
  thread_local Scratch scratch;
  return scratch;
}
}  // namespace

void DynamicsModel::JacobianWrtStateControl(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                            VectorRef x_next, MatrixRef jacobian) const {
  Scratch& s = ThreadScratch();
  s.jacobian.resize(nx_, nz());
  Jacobian(x, u, p, x_next, s.jacobian);
  jacobian = s.jacobian.leftCols(nx_ + nu_);
}

void DynamicsModel::WeightedHessianWrtStateControl(const ConstVectorRef& x, const ConstVectorRef& u,
                                                   const ConstVectorRef& p, const ConstVectorRef& lambda,
                                                   MatrixRef hessian) const {
  Scratch& s = ThreadScratch();
  s.hessian.resize(nz(), nz());
  WeightedHessian(x, u, p, lambda, s.hessian);
  hessian = s.hessian.topLeftCorner(nx_ + nu_, nx_ + nu_);
}

void DynamicsModel::WeightedHessianParameterColumns(const ConstVectorRef& x, const ConstVectorRef& u,
                                                    const ConstVectorRef& p, const ConstVectorRef& lambda,
                                                    MatrixRef columns) const {
  Scratch& s = ThreadScratch();
  s.hessian.resize(nz(), nz());
  WeightedHessian(x, u, p, lambda, s.hessian);
  columns = s.hessian.rightCols(np_);
}

double CostModel::GradientWrtStateControl(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                          VectorRef gradient) const {
  Scratch& s = ThreadScratch();
  s.vector.resize(nz());
  const double value = Gradient(x, u, p, s.vector);
  gradient = s.vector.head(nx_ + nu_);
  return value;
}

double CostModel::GradientAndHessianWrtStateControl(const ConstVectorRef& x, const ConstVectorRef& u,
                                                    const ConstVectorRef& p, VectorRef gradient,
                                                    MatrixRef hessian) const {
  Scratch& s = ThreadScratch();
  s.vector.resize(nz());
  s.hessian.resize(nz(), nz());
  const double value = GradientAndHessian(x, u, p, s.vector, s.hessian);
  gradient = s.vector.head(nx_ + nu_);
  hessian = s.hessian.topLeftCorner(nx_ + nu_, nx_ + nu_);
  return value;
}

CostModel::CostModel(int nx, int nu, int np) : nx_(nx), nu_(nu), np_(np) {
  CheckDimension("cost", "nx", nx, 1);
  CheckDimension("cost", "nu", nu, 0);
  CheckDimension("cost", "np", np, 0);
}

ConstraintModel::ConstraintModel(int nc, int nx, int nu, int np) : nc_(nc), nx_(nx), nu_(nu), np_(np) {
  CheckDimension("constraint", "nc", nc, 1);
  CheckDimension("constraint", "nx", nx, 1);
  CheckDimension("constraint", "nu", nu, 0);
  CheckDimension("constraint", "np", np, 0);
}

InitialStateModel::InitialStateModel(int nx, int np) : nx_(nx), np_(np) {
  CheckDimension("initial_state", "nx", nx, 1);
  CheckDimension("initial_state", "np", np, 1);
}

}  // namespace ocp
