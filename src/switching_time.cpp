#include "ocp/switching_time.h"

#include <cmath>

namespace ocp {
namespace {

// a + b for two costs of the same sizes (stage or terminal). Scratch for b's derivatives is
// thread_local, so the sum stays thread-safe and allocates only on a thread's first call.
class CostSum final : public CostModel {
 public:
  CostSum(std::shared_ptr<const CostModel> a, std::shared_ptr<const CostModel> b)
      : CostModel(a->nx(), a->nu(), a->np()), a_(std::move(a)), b_(std::move(b)) {}
  double Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p) const override {
    return a_->Evaluate(x, u, p) + b_->Evaluate(x, u, p);
  }
  double Gradient(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                  VectorRef gradient) const override {
    Vector& g = Scratch();
    const double value = a_->Gradient(x, u, p, gradient) + b_->Gradient(x, u, p, g);
    gradient += g;
    return value;
  }
  double GradientAndHessian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                            VectorRef gradient, MatrixRef hessian) const override {
    Vector& g = Scratch();
    thread_local Matrix h;
    h.resize(nz(), nz());
    const double value = a_->GradientAndHessian(x, u, p, gradient, hessian) + b_->GradientAndHessian(x, u, p, g, h);
    gradient += g;
    hessian += h;
    return value;
  }
  // The parts' references where they have one (their own derivatives where not).
  bool GradientAndHessianReference(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                                   VectorRef gradient, MatrixRef hessian) const override {
    Vector& g = Scratch();
    thread_local Matrix h;
    h.resize(nz(), nz());
    bool any = a_->GradientAndHessianReference(x, u, p, gradient, hessian);
    if (!any) a_->GradientAndHessian(x, u, p, gradient, hessian);
    if (b_->GradientAndHessianReference(x, u, p, g, h)) {
      any = true;
    } else {
      b_->GradientAndHessian(x, u, p, g, h);
    }
    gradient += g;
    hessian += h;
    return any;
  }
  bool HasConstantHessian() const override { return a_->HasConstantHessian() && b_->HasConstantHessian(); }
  DerivativeSource derivative_source() const override { return a_->derivative_source(); }

 private:
  Vector& Scratch() const {
    thread_local Vector g;
    g.resize(nz());
    return g;
  }
  std::shared_ptr<const CostModel> a_, b_;
};

// ½ w (Σ_{i<M} θ_i − T)², a terminal cost on z = (x, θ).
class TotalTimePenalty final : public CostModel {
 public:
  TotalTimePenalty(int nx, int np, int modes, double total, double weight)
      : CostModel(nx, 0, np), modes_(modes), total_(total), weight_(weight) {}
  double Evaluate(const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef& p) const override {
    const double e = p.head(modes_).sum() - total_;
    return 0.5 * weight_ * e * e;
  }
  double Gradient(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                  VectorRef gradient) const override {
    gradient.setZero();
    gradient.segment(nx(), modes_).setConstant(weight_ * (p.head(modes_).sum() - total_));
    return Evaluate(x, u, p);
  }
  double GradientAndHessian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                            VectorRef gradient, MatrixRef hessian) const override {
    hessian.setZero();
    hessian.block(nx(), nx(), modes_, modes_).setConstant(weight_);
    return Gradient(x, u, p, gradient);
  }
  bool HasConstantHessian() const override { return true; }
  DerivativeSource derivative_source() const override { return DerivativeSource::kAnalytic; }

 private:
  int modes_;
  double total_, weight_;
};

// Σ_{i<M} θ_i − T = 0 (appended to an existing terminal constraint, if any).
class TotalTimeConstraint final : public ConstraintModel {
 public:
  TotalTimeConstraint(int nx, int np, int modes, double total)
      : ConstraintModel(1, nx, 0, np), modes_(modes), total_(total) {}
  void Evaluate(const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef& p, VectorRef value) const override {
    value[0] = p.head(modes_).sum() - total_;
  }
  void Jacobian(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p, VectorRef value,
                MatrixRef jacobian) const override {
    Evaluate(x, u, p, value);
    jacobian.setZero();
    jacobian.block(0, nx(), 1, modes_).setOnes();
  }
  void WeightedHessian(const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef&,
                       MatrixRef hessian) const override {
    hessian.setZero();  // linear
  }
  DerivativeSource derivative_source() const override { return DerivativeSource::kAnalytic; }

 private:
  int modes_;
  double total_;
};

std::shared_ptr<const CostModel> Sum(std::shared_ptr<const CostModel> a, std::shared_ptr<const CostModel> b) {
  if (!a) return b;
  if (!b) return a;
  return std::make_shared<const CostSum>(std::move(a), std::move(b));
}

}  // namespace

std::vector<int> ModeStartStages(const SwitchingTimeDefinition& d) {
  std::vector<int> starts = {0};
  for (const Mode& m : d.modes) starts.push_back(starts.back() + m.stages);
  return starts;
}

Vector StageTimes(const SwitchingTimeDefinition& d, const ConstVectorRef& durations) {
  const std::vector<int> starts = ModeStartStages(d);
  Vector times(starts.back() + 1);
  double begin = 0.0;
  for (size_t i = 0; i < d.modes.size(); ++i) {
    for (int k = starts[i]; k <= starts[i + 1]; ++k)
      times[k] = begin + durations[i] * (k - starts[i]) / d.modes[i].stages;
    begin += durations[i];
  }
  return times;
}

Problem MakeSwitchingTimeProblem(const SwitchingTimeDefinition& d) {
  const int M = static_cast<int>(d.modes.size());
  if (M == 0) throw InvalidProblemError("modes", "at least one mode is needed");
  for (int i = 0; i < M; ++i) {
    const Mode& m = d.modes[i];
    const std::string field = "modes[" + std::to_string(i) + "]";
    if (!m.dynamics || !m.running_cost || !m.end_cost_as_stage || !m.end_cost_as_terminal)
      throw InvalidProblemError(field, "incomplete mode: build it with MakeMode");
    if (m.dynamics->np() < M) throw InvalidProblemError(field, "compiled for fewer modes than the problem has");
    if (m.dynamics->nx() != d.modes[0].dynamics->nx() || m.dynamics->nu() != d.modes[0].dynamics->nu() ||
        m.dynamics->np() != d.modes[0].dynamics->np())
      throw InvalidProblemError(field, "state, control or parameter size differs from modes[0]");
    if (m.path_constraint && m.path_constraint->np() != m.dynamics->np())
      throw InvalidProblemError(field + ".path_constraint", "compiled for another number of modes or parameters");
  }
  const int nx = d.modes[0].dynamics->nx(), np = d.modes[0].dynamics->np(), P = np - M;
  if (d.durations.size() != M) throw InvalidProblemError("durations", "size must equal the number of modes");
  if (!(d.min_duration > 0.0) || !(d.max_duration > d.min_duration))
    throw InvalidProblemError("min_duration", "need 0 < min_duration < max_duration");
  for (int i = 0; i < M; ++i)
    if (!(d.durations[i] >= d.min_duration && d.durations[i] <= d.max_duration))
      throw InvalidProblemError("durations[" + std::to_string(i) + "]", "outside [min_duration, max_duration]");
  if (d.physical_parameters.size() != P)
    throw InvalidProblemError("physical_parameters", "size must equal the modes' kNp (" + std::to_string(P) + ")");
  if (d.total_time_rule != TotalTimeRule::kFree && !(d.total_time > M * d.min_duration))
    throw InvalidProblemError("total_time", "must exceed modes × min_duration");
  if (d.total_time_rule == TotalTimeRule::kPenalty && !(d.total_time_penalty > 0.0))
    throw InvalidProblemError("total_time_penalty", "must be > 0");

  ProblemDefinition def;
  def.name = d.name;
  const Bounds fallback = d.control_bounds;
  for (int i = 0; i < M; ++i) {
    const Mode& m = d.modes[i];
    for (int k = 0; k < m.stages; ++k) {
      std::shared_ptr<const CostModel> cost = m.running_cost;
      if (k == 0 && i > 0) cost = Sum(cost, d.modes[i - 1].end_cost_as_stage);  // e^(i-1) at mode i's first state
      def.stages.push_back({m.dynamics, cost, m.path_constraint});
      def.stage_control_bounds.push_back(m.control_bounds.size() > 0 ? m.control_bounds : fallback);
    }
  }
  std::shared_ptr<const CostModel> terminal = Sum(d.modes[M - 1].end_cost_as_terminal, d.final_cost);
  if (d.total_time_rule == TotalTimeRule::kPenalty)
    terminal = Sum(terminal, std::make_shared<const TotalTimePenalty>(nx, np, M, d.total_time, d.total_time_penalty));
  def.terminal_cost = terminal;
  if (d.total_time_rule == TotalTimeRule::kConstraint)
    def.terminal_constraint = std::make_shared<const TotalTimeConstraint>(nx, np, M, d.total_time);
  def.x0 = d.x0;
  def.state_bounds = d.state_bounds;
  def.theta.resize(np);
  def.theta << d.durations, d.physical_parameters;
  Vector lower(np), upper(np);
  lower.head(M).setConstant(d.min_duration);
  upper.head(M).setConstant(d.max_duration);
  if (P > 0) {
    lower.tail(P) = d.physical_bounds.size() ? d.physical_bounds.lower : Vector::Constant(P, -INFINITY);
    upper.tail(P) = d.physical_bounds.size() ? d.physical_bounds.upper : Vector::Constant(P, INFINITY);
  }
  def.theta_bounds = Bounds::Box(lower, upper);
  def.initial_controls = d.initial_controls;
  def.initial_states = d.initial_states;
  def.time_step = 1.0 / d.modes[0].stages;  // normalised; physical times: StageTimes
  def.state_names = d.state_names;
  def.control_names = d.control_names;
  if (d.physical_parameter_names.size() == static_cast<size_t>(P)) {
    for (const Mode& m : d.modes) def.parameter_names.push_back("duration of " + m.name + " [s]");
    for (const std::string& name : d.physical_parameter_names) def.parameter_names.push_back(name);
  }
  return Problem(std::move(def));
}

}  // namespace ocp
