// Adapters from templated model code to the runtime model interfaces, with exact derivatives:
// first order by ceres::Jet<double, nz> (fixed-size, on the stack), second order by
// forward-over-reverse on a per-thread HessianTape (hessian_tape.h: λ·∇²F at a few Jacobians'
// cost; the tape's buffers are reused, so nothing is allocated per call after a thread's first),
// or, below kMinTapeDirections directions, where recording costs more than it saves, by
// SecondOrderJet<N> on the stack.
// SecondOrderJet<nz> (dense Hessians carried forward, the engine before the tape) stays as the
// test oracle: the ...Reference members compute the same quantities the old way.
// The ...WrtStateControl members differentiate (x, u) only, θ held fixed: DDP and iLQR seed
// nx + nu directions instead of nz.
//
// A model is written once as a struct with compile-time dimensions and a templated call
// operator; the same source then runs with double, ceres::Jet (and so with Ceres'
// AutoDiffCostFunction) and SecondOrderJet. Write constants as plain doubles or T(c), and call
// elementary functions unqualified after `using std::sin;` etc.
//
//   continuous model   kNx, kNu, kNp;  template <class T> void operator()(const T* x, const T* u, const T* p, T* xdot) const;
//   discrete map       kNx, kNu, kNp;  template <class T> void operator()(const T* x, const T* u, const T* p, T* x_next) const;
//   stage cost         kNx, kNu, kNp;  template <class T> T operator()(const T* x, const T* u, const T* p) const;
//   terminal cost      kNx, kNp;       template <class T> T operator()(const T* x, const T* p) const;
//   initial state      kNx, kNp;       template <class T> void operator()(const T* p, T* x0) const;
//   path constraint    kNc, kNx, kNu, kNp; template <class T> void operator()(const T* x, const T* u, const T* p, T* g) const;
//   terminal constraint kNc, kNx, kNp; template <class T> void operator()(const T* x, const T* p, T* c) const;
//
// Outputs must not alias inputs.
#pragma once

#include <ceres/jet.h>

#include <array>
#include <cmath>
#include <memory>
#include <type_traits>
#include <utility>

#include "ocp/constraint_model.h"
#include "ocp/cost_model.h"
#include "ocp/initial_state_model.h"
#include "ocp/hessian_tape.h"
#include "ocp/integrator.h"
#include "ocp/second_order_jet.h"

namespace ocp {

// A continuous model turned into a discrete map by a named integrator over a stage of length
// dt, in `steps` equal steps (1: one step per stage; integrator.h, IntegrateSteps).
template <class ContinuousModel>
struct Discretized {
  static constexpr int kNx = ContinuousModel::kNx;
  static constexpr int kNu = ContinuousModel::kNu;
  static constexpr int kNp = ContinuousModel::kNp;

  // Throws InvalidProblemError for an unknown integrator, a stage length that is not finite and
  // > 0, or steps < 1.
  Discretized(ContinuousModel model_in, Integrator integrator_in, double dt_in, int steps_in = 1)
      : model(std::move(model_in)), integrator(integrator_in), dt(dt_in), steps(steps_in) {
    ValidateIntegrator(integrator);
    ValidateIntegratorSteps(steps);
    if (!(std::isfinite(dt) && dt > 0.0)) {
      throw InvalidProblemError("time_step", "must be finite and > 0, got " + std::to_string(dt));
    }
  }

  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* x_next) const {
    IntegrateSteps(model, integrator, dt, steps, x, u, p, x_next);
  }
  // The stage with `refinement` times as many steps (DynamicsModel::EvaluateRefined).
  template <class T>
  void Refined(int refinement, const T* x, const T* u, const T* p, T* x_next) const {
    IntegrateSteps(model, integrator, dt, steps * refinement, x, u, p, x_next);
  }

  ContinuousModel model;  // ẋ = f(x, u; θ)
  Integrator integrator;  // the one-step rule
  double dt;              // the stage's length [s]
  int steps = 1;          // integrator steps per stage, each dt / steps
};

// The Jet kernels below (first derivatives) inline everything they call: the model, the
// integrator, every Jet operation. Left to its heuristics the compiler stops inlining in a
// translation unit that also holds the model's tape instantiation, whose operations are forced
// inline (hessian_tape.h). Measured (bench/derivatives_benchmark, 31 autodiff tasks): Jacobians
// at a median 0.57× their time without it. Off under the sanitizers (derivative_scalar_support.h).
#if (defined(__GNUC__) || defined(__clang__)) && !defined(OCP_NO_FORCED_INLINE)
#define OCP_AUTODIFF_FLATTEN __attribute__((flatten))
#else
#define OCP_AUTODIFF_FLATTEN
#endif

namespace autodiff_internal {
// Whether a discrete map can integrate its stage more finely (see AutoDiffDynamics::EvaluateRefined).
template <class Map, class = void>
struct HasRefinedStep : std::false_type {};
template <class Map>
struct HasRefinedStep<Map, std::void_t<decltype(std::declval<const Map&>().Refined(
                               1, static_cast<const double*>(nullptr), static_cast<const double*>(nullptr),
                               static_cast<const double*>(nullptr), static_cast<double*>(nullptr)))>>
    : std::true_type {};

// The three input blocks (x, u, p) of a kernel as scalars of type S. Seeded: the first ND
// variables of z = (x, u, p) carry a direction each, the rest are constants.
template <class S, int NX, int NU, int NP>
struct Inputs {
  std::array<S, NX> x;
  std::array<S, NU> u;
  std::array<S, NP> p;
  template <class F>
  auto Call(const F& f) const {
    return f(x.data(), u.data(), p.data());
  }
  template <class F, class Out>
  void Call(const F& f, Out* out) const {
    f(x.data(), u.data(), p.data(), out);
  }
};
// Forward-mode jets (ceres::Jet or SecondOrderJet): variable i < ND is Jet(value, i).
template <class Jet, int ND, int NX, int NU, int NP>
Inputs<Jet, NX, NU, NP> SeedJets(const double* x, const double* u, const double* p) {
  Inputs<Jet, NX, NU, NP> in;
  for (int i = 0; i < NX; ++i) in.x[i] = i < ND ? Jet(x[i], i) : Jet(x[i]);
  for (int i = 0; i < NU; ++i) in.u[i] = NX + i < ND ? Jet(u[i], NX + i) : Jet(u[i]);
  for (int i = 0; i < NP; ++i) in.p[i] = NX + NU + i < ND ? Jet(p[i], NX + NU + i) : Jet(p[i]);
  return in;
}
// Taped inputs on a cleared tape: variable i < ND is recorded in direction i.
template <int ND, int NX, int NU, int NP>
Inputs<TapedScalar<ND>, NX, NU, NP> SeedTape(HessianTape<ND>& tape, const double* x, const double* u, const double* p) {
  using S = TapedScalar<ND>;
  tape.Clear();
  Inputs<S, NX, NU, NP> in;
  for (int i = 0; i < NX; ++i) in.x[i] = i < ND ? tape.Input(x[i], i) : S(x[i]);
  for (int i = 0; i < NU; ++i) in.u[i] = NX + i < ND ? tape.Input(u[i], NX + i) : S(u[i]);
  for (int i = 0; i < NP; ++i) in.p[i] = NX + NU + i < ND ? tape.Input(p[i], NX + NU + i) : S(p[i]);
  return in;
}
// Below this many directions dense second-order jets beat the tape (O(N²) per operation, but
// no recording): measured by bench/derivatives_benchmark, the two cost the same at N = 3.
constexpr int kMinTapeDirections = 4;

// The evaluation kernels every adapter below uses, for a function f(x, u, p, out[NO]) or a scalar
// f(x, u, p) of blocks of sizes NX, NU, NP, differentiated with respect to the first ND variables.
template <int ND, int NX, int NU, int NP, int NO, class F>
OCP_AUTODIFF_FLATTEN void VectorJacobian(const F& f, const double* x, const double* u, const double* p,
                                         double* value, MatrixRef jacobian) {
  using Jet = ceres::Jet<double, ND>;
  std::array<Jet, NO> out;
  SeedJets<Jet, ND, NX, NU, NP>(x, u, p).Call(f, out.data());
  for (int i = 0; i < NO; ++i) {
    value[i] = out[i].a;
    jacobian.row(i) = out[i].v.transpose();
  }
}
// hessian = Σ_i λ_i ∇²f_i.
template <int ND, int NX, int NU, int NP, int NO, class F>
void VectorWeightedHessian(const F& f, const double* x, const double* u, const double* p, const double* lambda,
                           MatrixRef hessian) {
  if constexpr (ND < kMinTapeDirections) {
    using Jet = SecondOrderJet<ND>;
    std::array<Jet, NO> out;
    SeedJets<Jet, ND, NX, NU, NP>(x, u, p).Call(f, out.data());
    typename Jet::Hessian sum = Jet::Hessian::Zero();
    for (int i = 0; i < NO; ++i) sum += lambda[i] * out[i].h;
    hessian = sum;
  } else {
    HessianTape<ND>& tape = ThreadTape<ND>();
    std::array<TapedScalar<ND>, NO> out;
    const auto in = SeedTape<ND, NX, NU, NP>(tape, x, u, p);
    in.Call(f, out.data());
    typename HessianTape<ND>::Hessian sum;
    tape.ReverseHessian(out.data(), lambda, NO, sum);
    hessian = sum;
  }
}
// columns = the parameter columns of Σ_i λ_i ∇²f_i, (NX + NU + NP) × NP: forward-over-reverse
// with NP directions seeded on p alone and x, u recorded without tangents, so that the cost is
// NP directions' (a Gauss-Newton pass with the parameters' curvature, PddpOptions::theta_curvature),
// not the NX + NU + NP of the whole contraction.
template <int NX, int NU, int NP, int NO, class F>
void VectorWeightedHessianParameterColumns(const F& f, const double* x, const double* u, const double* p,
                                           const double* lambda, MatrixRef columns) {
  static_assert(NP > 0, "no parameters, no parameter columns");
  using S = TapedScalar<NP>;
  HessianTape<NP>& tape = ThreadTape<NP>();
  tape.Clear();
  Inputs<S, NX, NU, NP> in;
  for (int i = 0; i < NX; ++i) in.x[i] = tape.Input(x[i]);
  for (int i = 0; i < NU; ++i) in.u[i] = tape.Input(u[i]);
  for (int i = 0; i < NP; ++i) in.p[i] = tape.Input(p[i], i);
  std::array<S, NO> out;
  in.Call(f, out.data());
  tape.Reverse(out.data(), lambda, NO);
  for (int i = 0; i < NX; ++i) columns.row(i) = tape.HessianRow(in.x[i].index).transpose();
  for (int i = 0; i < NU; ++i) columns.row(NX + i) = tape.HessianRow(in.u[i].index).transpose();
  for (int i = 0; i < NP; ++i) columns.row(NX + NU + i) = tape.HessianRow(in.p[i].index).transpose();
}
template <int ND, int NX, int NU, int NP, class F>
OCP_AUTODIFF_FLATTEN double ScalarGradient(const F& f, const double* x, const double* u, const double* p,
                                           VectorRef gradient) {
  using Jet = ceres::Jet<double, ND>;
  const Jet value = SeedJets<Jet, ND, NX, NU, NP>(x, u, p).Call(f);
  gradient = value.v;
  return value.a;
}
template <int ND, int NX, int NU, int NP, class F>
double ScalarGradientAndHessian(const F& f, const double* x, const double* u, const double* p, VectorRef gradient,
                                MatrixRef hessian) {
  if constexpr (ND < kMinTapeDirections) {
    using Jet = SecondOrderJet<ND>;
    const Jet value = SeedJets<Jet, ND, NX, NU, NP>(x, u, p).Call(f);
    gradient = value.v;
    hessian = value.h;
    return value.a;
  } else {
    HessianTape<ND>& tape = ThreadTape<ND>();
    const auto in = SeedTape<ND, NX, NU, NP>(tape, x, u, p);
    const TapedScalar<ND> value = in.Call(f);
    const double one = 1.0;
    typename HessianTape<ND>::Hessian sum;
    tape.ReverseHessian(&value, &one, 1, sum);
    if (value.index >= 0) {
      gradient = value.scale * tape.TangentOf(value.index);
    } else {
      gradient.setZero();
    }
    hessian = sum;
    return value.a;
  }
}
// The oracles: the same by dense forward second-order jets in every direction.
template <int NX, int NU, int NP, class F>
double ScalarHessianBySecondOrderJet(const F& f, const double* x, const double* u, const double* p,
                                     VectorRef gradient, MatrixRef hessian) {
  using Jet = SecondOrderJet<NX + NU + NP>;
  const Jet value = SeedJets<Jet, NX + NU + NP, NX, NU, NP>(x, u, p).Call(f);
  gradient = value.v;
  hessian = value.h;
  return value.a;
}
template <int NX, int NU, int NP, int NO, class F>
void VectorWeightedHessianBySecondOrderJet(const F& f, const double* x, const double* u, const double* p,
                                           const double* lambda, MatrixRef hessian) {
  using Jet = SecondOrderJet<NX + NU + NP>;
  std::array<Jet, NO> out;
  SeedJets<Jet, NX + NU + NP, NX, NU, NP>(x, u, p).Call(f, out.data());
  hessian.setZero();
  for (int i = 0; i < NO; ++i) hessian += lambda[i] * out[i].h;
}
}  // namespace autodiff_internal

// DynamicsModel for a templated discrete map (see the top of this file).
template <class Map>
class AutoDiffDynamics final : public DynamicsModel {
 public:
  static constexpr int kNx = Map::kNx, kNu = Map::kNu, kNp = Map::kNp;
  static constexpr int kNz = kNx + kNu + kNp;

  explicit AutoDiffDynamics(Map map) : DynamicsModel(kNx, kNu, kNp), map_(std::move(map)) {}
  // A map with a Refined(refinement, x, u, p, x_next) member (Discretized, TimeVaryingDiscretized)
  // is a discretised continuous model; any other map has no refinement.
  bool EvaluateRefined(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, int refinement,
                       VectorRef x_next) const override {
    if constexpr (autodiff_internal::HasRefinedStep<Map>::value) {
      map_.Refined(refinement, x.data(), u.data(), p.data(), x_next.data());
      return true;
    } else {
      (void)x, (void)u, (void)p, (void)refinement, (void)x_next;
      return false;
    }
  }
  // The wrapped templated map (e.g. to read its time step).
  const Map& map() const { return map_; }

  void Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                VectorRef x_next) const override {
    map_(x.data(), u.data(), p.data(), x_next.data());
  }
  void Jacobian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                VectorRef x_next, MatrixRef jacobian) const override {
    autodiff_internal::VectorJacobian<kNz, kNx, kNu, kNp, kNx>(map_, x.data(), u.data(), p.data(), x_next.data(),
                                                                jacobian);
  }
  void JacobianWrtStateControl(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                               VectorRef x_next, MatrixRef jacobian) const override {
    autodiff_internal::VectorJacobian<kNx + kNu, kNx, kNu, kNp, kNx>(map_, x.data(), u.data(), p.data(),
                                                                      x_next.data(), jacobian);
  }
  void WeightedHessian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                       const ConstVectorRef& lambda, MatrixRef hessian) const override {
    autodiff_internal::VectorWeightedHessian<kNz, kNx, kNu, kNp, kNx>(map_, x.data(), u.data(), p.data(),
                                                                       lambda.data(), hessian);
  }
  void WeightedHessianWrtStateControl(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                      const ConstVectorRef& lambda, MatrixRef hessian) const override {
    autodiff_internal::VectorWeightedHessian<kNx + kNu, kNx, kNu, kNp, kNx>(map_, x.data(), u.data(), p.data(),
                                                                             lambda.data(), hessian);
  }
  void WeightedHessianParameterColumns(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                       const ConstVectorRef& lambda, MatrixRef columns) const override {
    if constexpr (kNp > 0) {
      autodiff_internal::VectorWeightedHessianParameterColumns<kNx, kNu, kNp, kNx>(map_, x.data(), u.data(), p.data(),
                                                                                  lambda.data(), columns);
    } else {
      (void)x, (void)u, (void)p, (void)lambda, (void)columns;
    }
  }
  // The oracle for WeightedHessian: dense forward second-order jets.
  bool WeightedHessianReference(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                const ConstVectorRef& lambda, MatrixRef hessian) const override {
    autodiff_internal::VectorWeightedHessianBySecondOrderJet<kNx, kNu, kNp, kNx>(map_, x.data(), u.data(), p.data(),
                                                                                lambda.data(), hessian);
    return true;
  }
  // Every output's Hessian at once, by dense second-order jets (one pass).
  void SecondOrderDerivatives(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                              VectorRef x_next, MatrixRef jacobian, MatrixRef hessians) const override {
    using Jet = SecondOrderJet<kNz>;
    std::array<Jet, kNx> out;
    autodiff_internal::SeedJets<Jet, kNz, kNx, kNu, kNp>(x.data(), u.data(), p.data()).Call(map_, out.data());
    for (int i = 0; i < kNx; ++i) {
      x_next[i] = out[i].a;
      jacobian.row(i) = out[i].v.transpose();
      hessians.middleRows(i * kNz, kNz) = out[i].h;
    }
  }
  DerivativeSource derivative_source() const override { return DerivativeSource::kAutomatic; }

 private:
  Map map_;
};

namespace autodiff_internal {
// Whether a templated cost declares `static constexpr bool kConstantHessian = true` (quadratic
// costs: their Hessian is computed once per stage by solvers that cache it).
template <class Cost, class = void>
struct DeclaresConstantHessian : std::false_type {};
template <class Cost>
struct DeclaresConstantHessian<Cost, std::void_t<decltype(Cost::kConstantHessian)>>
    : std::integral_constant<bool, Cost::kConstantHessian> {};
}  // namespace autodiff_internal

// CostModel for a templated stage cost ℓ(x, u; θ).
template <class Cost>
class AutoDiffStageCost final : public CostModel {
 public:
  static constexpr int kNx = Cost::kNx, kNu = Cost::kNu, kNp = Cost::kNp;
  static constexpr int kNz = kNx + kNu + kNp;

  explicit AutoDiffStageCost(Cost cost) : CostModel(kNx, kNu, kNp), cost_(std::move(cost)) {}
  const Cost& cost() const { return cost_; }

  double Evaluate(const ConstVectorRef& x, const ConstVectorRef& u,
                  const ConstVectorRef& p) const override {
    return cost_(x.data(), u.data(), p.data());
  }
  double Gradient(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                  VectorRef gradient) const override {
    return autodiff_internal::ScalarGradient<kNz, kNx, kNu, kNp>(cost_, x.data(), u.data(), p.data(), gradient);
  }
  double GradientWrtStateControl(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                 VectorRef gradient) const override {
    return autodiff_internal::ScalarGradient<kNx + kNu, kNx, kNu, kNp>(cost_, x.data(), u.data(), p.data(),
                                                                        gradient);
  }
  double GradientAndHessian(const ConstVectorRef& x, const ConstVectorRef& u,
                            const ConstVectorRef& p, VectorRef gradient,
                            MatrixRef hessian) const override {
    return autodiff_internal::ScalarGradientAndHessian<kNz, kNx, kNu, kNp>(cost_, x.data(), u.data(), p.data(),
                                                                            gradient, hessian);
  }
  double GradientAndHessianWrtStateControl(const ConstVectorRef& x, const ConstVectorRef& u,
                                           const ConstVectorRef& p, VectorRef gradient,
                                           MatrixRef hessian) const override {
    return autodiff_internal::ScalarGradientAndHessian<kNx + kNu, kNx, kNu, kNp>(cost_, x.data(), u.data(),
                                                                                  p.data(), gradient, hessian);
  }
  // The oracle for GradientAndHessian: dense forward second-order jets.
  bool GradientAndHessianReference(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                   VectorRef gradient, MatrixRef hessian) const override {
    autodiff_internal::ScalarHessianBySecondOrderJet<kNx, kNu, kNp>(cost_, x.data(), u.data(), p.data(), gradient,
                                                                     hessian);
    return true;
  }
  bool HasConstantHessian() const override { return autodiff_internal::DeclaresConstantHessian<Cost>::value; }
  DerivativeSource derivative_source() const override { return DerivativeSource::kAutomatic; }

 private:
  Cost cost_;
};

// CostModel (nu = 0) for a templated terminal cost Φ(x; θ).
template <class Cost>
class AutoDiffTerminalCost final : public CostModel {
 public:
  static constexpr int kNx = Cost::kNx, kNp = Cost::kNp;
  static constexpr int kNz = kNx + kNp;

  explicit AutoDiffTerminalCost(Cost cost) : CostModel(kNx, 0, kNp), cost_{std::move(cost)} {}
  const Cost& cost() const { return cost_.terminal; }

  double Evaluate(const ConstVectorRef& x, const ConstVectorRef&,
                  const ConstVectorRef& p) const override {
    return cost_.terminal(x.data(), p.data());
  }
  double Gradient(const ConstVectorRef& x, const ConstVectorRef&, const ConstVectorRef& p,
                  VectorRef gradient) const override {
    return autodiff_internal::ScalarGradient<kNz, kNx, 0, kNp>(cost_, x.data(), nullptr, p.data(), gradient);
  }
  double GradientWrtStateControl(const ConstVectorRef& x, const ConstVectorRef&, const ConstVectorRef& p,
                                 VectorRef gradient) const override {
    return autodiff_internal::ScalarGradient<kNx, kNx, 0, kNp>(cost_, x.data(), nullptr, p.data(), gradient);
  }
  double GradientAndHessian(const ConstVectorRef& x, const ConstVectorRef&, const ConstVectorRef& p,
                            VectorRef gradient, MatrixRef hessian) const override {
    return autodiff_internal::ScalarGradientAndHessian<kNz, kNx, 0, kNp>(cost_, x.data(), nullptr, p.data(),
                                                                          gradient, hessian);
  }
  double GradientAndHessianWrtStateControl(const ConstVectorRef& x, const ConstVectorRef&, const ConstVectorRef& p,
                                           VectorRef gradient, MatrixRef hessian) const override {
    return autodiff_internal::ScalarGradientAndHessian<kNx, kNx, 0, kNp>(cost_, x.data(), nullptr, p.data(),
                                                                          gradient, hessian);
  }
  bool GradientAndHessianReference(const ConstVectorRef& x, const ConstVectorRef&, const ConstVectorRef& p,
                                   VectorRef gradient, MatrixRef hessian) const override {
    autodiff_internal::ScalarHessianBySecondOrderJet<kNx, 0, kNp>(cost_, x.data(), nullptr, p.data(), gradient,
                                                                   hessian);
    return true;
  }
  bool HasConstantHessian() const override { return autodiff_internal::DeclaresConstantHessian<Cost>::value; }
  DerivativeSource derivative_source() const override { return DerivativeSource::kAutomatic; }

 private:
  // Φ(x; θ) called as ℓ(x, u; θ) with no u, so the stage-cost kernels serve it.
  struct AsStage {
    Cost terminal;
    template <class T>
    T operator()(const T* x, const T*, const T* p) const {
      return terminal(x, p);
    }
  };
  AsStage cost_;
};

// InitialStateModel for a templated x_0(θ).
template <class Init>
class AutoDiffInitialState final : public InitialStateModel {
 public:
  static constexpr int kNx = Init::kNx, kNp = Init::kNp;
  static_assert(kNp > 0, "an initial state that depends on no parameter is a fixed x0");

  explicit AutoDiffInitialState(Init init) : InitialStateModel(kNx, kNp), init_{std::move(init)} {}

  void Evaluate(const ConstVectorRef& p, VectorRef x0) const override { init_.init(p.data(), x0.data()); }
  void Jacobian(const ConstVectorRef& p, VectorRef x0, MatrixRef jacobian) const override {
    autodiff_internal::VectorJacobian<kNp, 0, 0, kNp, kNx>(init_, nullptr, nullptr, p.data(), x0.data(), jacobian);
  }
  void WeightedHessian(const ConstVectorRef& p, const ConstVectorRef& lambda,
                       MatrixRef hessian) const override {
    autodiff_internal::VectorWeightedHessian<kNp, 0, 0, kNp, kNx>(init_, nullptr, nullptr, p.data(), lambda.data(),
                                                                   hessian);
  }
  bool WeightedHessianReference(const ConstVectorRef& p, const ConstVectorRef& lambda,
                                MatrixRef hessian) const override {
    autodiff_internal::VectorWeightedHessianBySecondOrderJet<0, 0, kNp, kNx>(init_, nullptr, nullptr, p.data(),
                                                                            lambda.data(), hessian);
    return true;
  }
  DerivativeSource derivative_source() const override { return DerivativeSource::kAutomatic; }

 private:
  // x_0(θ) called as f(x, u, p, out) with empty x and u, so the vector kernels serve it.
  struct AsMap {
    Init init;
    template <class T>
    void operator()(const T*, const T*, const T* p, T* x0) const {
      init(p, x0);
    }
  };
  AsMap init_;
};

// ConstraintModel for a templated path constraint g(x, u; θ) (kNu = 0: a terminal constraint
// through TerminalConstraintFunctor).
template <class Constraint>
class AutoDiffConstraint final : public ConstraintModel {
 public:
  static constexpr int kNc = Constraint::kNc, kNx = Constraint::kNx, kNu = Constraint::kNu, kNp = Constraint::kNp;
  static constexpr int kNz = kNx + kNu + kNp;

  explicit AutoDiffConstraint(Constraint c) : ConstraintModel(kNc, kNx, kNu, kNp), c_(std::move(c)) {}

  void Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                VectorRef value) const override {
    c_(x.data(), u.data(), p.data(), value.data());
  }
  void Jacobian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, VectorRef value,
                MatrixRef jacobian) const override {
    autodiff_internal::VectorJacobian<kNz, kNx, kNu, kNp, kNc>(c_, x.data(), u.data(), p.data(), value.data(),
                                                                jacobian);
  }
  void WeightedHessian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                       const ConstVectorRef& lambda, MatrixRef hessian) const override {
    autodiff_internal::VectorWeightedHessian<kNz, kNx, kNu, kNp, kNc>(c_, x.data(), u.data(), p.data(),
                                                                       lambda.data(), hessian);
  }
  bool WeightedHessianReference(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                const ConstVectorRef& lambda, MatrixRef hessian) const override {
    autodiff_internal::VectorWeightedHessianBySecondOrderJet<kNx, kNu, kNp, kNc>(c_, x.data(), u.data(), p.data(),
                                                                                lambda.data(), hessian);
    return true;
  }
  DerivativeSource derivative_source() const override { return DerivativeSource::kAutomatic; }

 private:
  Constraint c_;
};

// A terminal constraint c(x; θ) seen as a path constraint with no control.
template <class Terminal>
struct TerminalConstraintFunctor {
  static constexpr int kNc = Terminal::kNc, kNx = Terminal::kNx, kNu = 0, kNp = Terminal::kNp;
  template <class T>
  void operator()(const T* x, const T*, const T* p, T* c) const {
    terminal(x, p, c);
  }
  Terminal terminal;
};

// Convenience constructors returning shared, immutable models.
template <class Map>
std::shared_ptr<const DynamicsModel> MakeAutoDiffDynamics(Map map) {
  return std::make_shared<const AutoDiffDynamics<Map>>(std::move(map));
}
template <class ContinuousModel>
std::shared_ptr<const DynamicsModel> MakeDiscretizedDynamics(ContinuousModel model, Integrator integrator,
                                                             double dt, int steps = 1) {
  return MakeAutoDiffDynamics(Discretized<ContinuousModel>(std::move(model), integrator, dt, steps));
}
template <class Cost>
std::shared_ptr<const CostModel> MakeAutoDiffStageCost(Cost cost) {
  return std::make_shared<const AutoDiffStageCost<Cost>>(std::move(cost));
}
template <class Cost>
std::shared_ptr<const CostModel> MakeAutoDiffTerminalCost(Cost cost) {
  return std::make_shared<const AutoDiffTerminalCost<Cost>>(std::move(cost));
}
template <class Constraint>
std::shared_ptr<const ConstraintModel> MakeAutoDiffTerminalConstraint(Constraint c) {
  return std::make_shared<const AutoDiffConstraint<TerminalConstraintFunctor<Constraint>>>(
      TerminalConstraintFunctor<Constraint>{std::move(c)});
}
template <class Constraint>
std::shared_ptr<const ConstraintModel> MakeAutoDiffPathConstraint(Constraint c) {
  return std::make_shared<const AutoDiffConstraint<Constraint>>(std::move(c));
}
template <class Init>
std::shared_ptr<const InitialStateModel> MakeAutoDiffInitialState(Init init) {
  return std::make_shared<const AutoDiffInitialState<Init>>(std::move(init));
}

}  // namespace ocp
