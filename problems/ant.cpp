#include "problems/ant.h"

#include <stdexcept>

#ifndef OCPBENCH_DATA_DIR
#define OCPBENCH_DATA_DIR "data"
#endif

#ifdef OCP_HAVE_MUJOCO
#include <mujoco/mujoco.h>

#include <mutex>
#include <unordered_map>

#include "ocp/autodiff.h"
#include "ocp/finite_difference.h"
#include "problems/quadratic_costs.h"
#endif

namespace ocp::tasks {

#ifndef OCP_HAVE_MUJOCO

bool HaveMujoco() { return false; }
std::string TakeMujocoWarnings() { return ""; }
namespace {
[[noreturn]] void NoMujoco() { throw std::runtime_error("this build has no MuJoCo (install libmujoco-dev and reconfigure)"); }
}  // namespace
std::shared_ptr<const DynamicsModel> MakeAntStep(int, const std::string&) { NoMujoco(); }
std::shared_ptr<const DynamicsModel> MakeAntDynamics(int, const std::string&) { NoMujoco(); }
Vector AntStandingState(const std::string&) { NoMujoco(); }
void AntTransitionFD(const Vector&, const Vector&, double, double, Matrix&, Matrix&, const std::string&) { NoMujoco(); }
std::shared_ptr<const CostModel> MakeAntStageCost(double, double, double) { NoMujoco(); }
std::shared_ptr<const CostModel> MakeAntTerminalCost(double) { NoMujoco(); }
Problem MakeAnt(const TaskOptions&) { NoMujoco(); }

#else

bool HaveMujoco() { return true; }

namespace {

// MuJoCo's warning handler is one global function pointer: warnings from every thread land here.
std::mutex warning_mutex;
int warning_count = 0;
std::string last_warning;
void CollectMujocoWarning(const char* message) {
  const std::lock_guard<std::mutex> lock(warning_mutex);
  ++warning_count;
  last_warning = message;
}
void InstallWarningHandler() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = CollectMujocoWarning; });
}

std::string ModelPath(const std::string& mjcf) {
  return mjcf.empty() ? std::string(OCPBENCH_DATA_DIR) + "/ant.xml" : mjcf;
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

std::shared_ptr<const mjModel> LoadModel(const std::string& mjcf) {
  InstallWarningHandler();
  char error[1000] = "";
  mjModel* m = mj_loadXML(ModelPath(mjcf).c_str(), nullptr, error, sizeof error);
  if (!m) throw std::runtime_error("MuJoCo cannot load '" + ModelPath(mjcf) + "': " + error);
  return std::shared_ptr<const mjModel>(m, ModelDeleter{});
}

// One thread's copy of the model and its data.
struct Workspace {
  std::unique_ptr<mjModel, ModelDeleter> model;
  std::unique_ptr<mjData, DataDeleter> data;
  double mass = -1.0;  // the torso mass the copy currently has
};

class AntStep final : public DynamicsModel {
 public:
  AntStep(std::shared_ptr<const mjModel> model, int frame_skip)
      : DynamicsModel(model->nq + model->nv, model->nu, 1), model_(std::move(model)), frame_skip_(frame_skip) {
    torso_ = mj_name2id(model_.get(), mjOBJ_BODY, "torso");
    if (torso_ < 0) throw std::runtime_error("ant model has no body 'torso'");
  }
  void Evaluate(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& p,
                VectorRef x_next) const override {
    Workspace& w = Local();
    SetMass(w, p[0]);
    mjData* d = w.data.get();
    const int nq = model_->nq, nv = model_->nv;
    mj_resetData(w.model.get(), d);
    for (int i = 0; i < nq; ++i) d->qpos[i] = x[i];
    for (int i = 0; i < nv; ++i) d->qvel[i] = x[nq + i];
    for (int i = 0; i < nu(); ++i) d->ctrl[i] = u[i];
    for (int k = 0; k < frame_skip_; ++k) mj_step(w.model.get(), d);
    for (int i = 0; i < nq; ++i) x_next[i] = d->qpos[i];
    for (int i = 0; i < nv; ++i) x_next[nq + i] = d->qvel[i];
  }
  void Jacobian(const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef&, VectorRef, MatrixRef) const override {
    throw std::logic_error("the MuJoCo ant step is a black box: wrap it in FiniteDifferenceDynamics");
  }
  void WeightedHessian(const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef&,
                       MatrixRef) const override {
    throw std::logic_error("the MuJoCo ant step is a black box: wrap it in FiniteDifferenceDynamics");
  }
  bool HasSecondDerivatives() const override { return false; }
  DerivativeSource derivative_source() const override { return DerivativeSource::kFiniteDifference; }

  // θ = torso mass: the body's mass, and its inertia in proportion.
  void SetMass(Workspace& w, double mass) const {
    if (mass == w.mass) return;
    if (!(mass > 0.0)) throw InvalidProblemError("theta[0]", "the torso mass must be > 0");
    const double scale = mass / model_->body_mass[torso_];
    w.model->body_mass[torso_] = mass;
    for (int i = 0; i < 3; ++i) w.model->body_inertia[3 * torso_ + i] = scale * model_->body_inertia[3 * torso_ + i];
    w.mass = mass;
  }
  Workspace& Local() const {
    thread_local std::unordered_map<const AntStep*, Workspace> spaces;
    Workspace& w = spaces[this];
    if (!w.model) {
      w.model.reset(mj_copyModel(nullptr, model_.get()));
      w.data.reset(mj_makeData(w.model.get()));
    }
    return w;
  }

 private:
  std::shared_ptr<const mjModel> model_;
  int frame_skip_, torso_ = -1;
};

// ℓ and Φ of the task (see the header), over the 29 states.
struct AntRunning {
  static constexpr int kNx = 29, kNu = 8, kNp = 1;
  double dt, goal, z0;
  template <class T>
  T operator()(const T* x, const T* u, const T*) const {
    T v = 100.0 * (x[0] - goal) * (x[0] - goal) + 100.0 * x[1] * x[1] + 10.0 * (x[2] - z0) * (x[2] - z0);
    for (int i = 0; i < 8; ++i) v += 0.1 * u[i] * u[i];
    for (int i = 15; i < 29; ++i) v += 0.01 * x[i] * x[i];
    return 0.5 * dt * v;
  }
};
struct AntTerminal {
  static constexpr int kNx = 29, kNp = 1;
  double goal;
  template <class T>
  T operator()(const T* x, const T*) const {
    T v = 1000.0 * (x[0] - goal) * (x[0] - goal) + 1000.0 * x[1] * x[1];
    for (int i = 15; i < 18; ++i) v += 10.0 * x[i] * x[i];
    return 0.5 * v;
  }
};

}  // namespace

std::shared_ptr<const DynamicsModel> MakeAntStep(int frame_skip, const std::string& mjcf) {
  if (frame_skip < 1) throw InvalidProblemError("frame_skip", "must be >= 1");
  return std::make_shared<const AntStep>(LoadModel(mjcf), frame_skip);
}

std::shared_ptr<const DynamicsModel> MakeAntDynamics(int frame_skip, const std::string& mjcf) {
  const AntConstants c;
  FiniteDifferenceOptions o;
  o.scheme = FiniteDifferenceOptions::Scheme::kCentral;
  o.relative_step = 1e-6;
  o.second_order = false;  // Gauss-Newton: no second differences of a contact simulation
  o.typical_magnitude = Vector::Ones(c.nq + c.nv + c.nu + 1);
  o.typical_magnitude[c.nq + c.nv + c.nu] = c.torso_mass;
  return std::make_shared<const FiniteDifferenceDynamics>(MakeAntStep(frame_skip, mjcf), o);
}

Vector AntStandingState(const std::string& mjcf) {
  const auto model = LoadModel(mjcf);
  std::unique_ptr<mjModel, ModelDeleter> m(mj_copyModel(nullptr, model.get()));
  std::unique_ptr<mjData, DataDeleter> d(mj_makeData(m.get()));
  for (int k = 0; k < 200; ++k) mj_step(m.get(), d.get());
  Vector x(m->nq + m->nv);
  for (int i = 0; i < m->nq; ++i) x[i] = d->qpos[i];
  for (int i = 0; i < m->nv; ++i) x[m->nq + i] = d->qvel[i];
  return x;
}

void AntTransitionFD(const Vector& x, const Vector& u, double mass, double eps, Matrix& A, Matrix& B,
                     const std::string& mjcf) {
  const auto model = LoadModel(mjcf);
  std::unique_ptr<mjModel, ModelDeleter> m(mj_copyModel(nullptr, model.get()));
  const int torso = mj_name2id(m.get(), mjOBJ_BODY, "torso");
  const double scale = mass / m->body_mass[torso];
  m->body_mass[torso] = mass;
  for (int i = 0; i < 3; ++i) m->body_inertia[3 * torso + i] *= scale;
  std::unique_ptr<mjData, DataDeleter> d(mj_makeData(m.get()));
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = x[i];
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = x[m->nq + i];
  for (int i = 0; i < m->nu; ++i) d->ctrl[i] = u[i];
  const int n = 2 * m->nv + m->na;
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMajor a(n, n), b(n, m->nu);
  mjd_transitionFD(m.get(), d.get(), eps, 1, a.data(), b.data(), nullptr, nullptr);
  A = a;
  B = b;
}

std::shared_ptr<const CostModel> MakeAntStageCost(double dt, double goal_x, double standing_height) {
  return MakeAutoDiffStageCost(AntRunning{dt, goal_x, standing_height});
}
std::shared_ptr<const CostModel> MakeAntTerminalCost(double goal_x) {
  return MakeAutoDiffTerminalCost(AntTerminal{goal_x});
}

std::string TakeMujocoWarnings() {
  const std::lock_guard<std::mutex> lock(warning_mutex);
  if (warning_count == 0) return "";
  std::string text = "MuJoCo: " + std::to_string(warning_count) + (warning_count == 1 ? " warning: " : " warnings, the last: ") +
                     last_warning;
  warning_count = 0;
  last_warning.clear();
  return text;
}

Problem MakeAnt(const TaskOptions& options) {
  const AntConstants c;
  const int T = options.horizon == 0 ? c.default_horizon : options.horizon;
  if (T < 1) throw InvalidProblemError("horizon", "must be >= 0 (0: the task's default)");
  const double dt = c.frame_skip * c.step;
  const Vector x0 = AntStandingState();
  ProblemDefinition def;
  def.name = "ant";
  def.stages = RepeatStage({MakeAntDynamics(c.frame_skip), MakeAntStageCost(dt, c.goal_x, x0[2])}, T);
  def.terminal_cost = MakeAntTerminalCost(c.goal_x);
  def.x0 = x0;
  def.theta = Vector::Constant(1, c.torso_mass);
  def.theta_bounds = Bounds::Box(Vector::Constant(1, 0.2), Vector::Constant(1, 20.0));
  def.control_bounds = Bounds::Box(Vector::Constant(c.nu, -1.0), Vector::Constant(c.nu, 1.0));
  def.time_step = dt;
  return Problem(std::move(def));
}

#endif

}  // namespace ocp::tasks
