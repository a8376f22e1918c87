#ifdef OCP_HAVE_MUJOCO
#include "problems/mujoco_runtime.h"

#include <mutex>
#include <stdexcept>

#include "ocp/problem.h"
#include "problems/ant.h"

#ifndef OCPBENCH_DATA_DIR
#define OCPBENCH_DATA_DIR "data"
#endif

namespace ocp::tasks {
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

}  // namespace

std::string TakeMujocoWarnings() {
  const std::lock_guard<std::mutex> lock(warning_mutex);
  if (warning_count == 0) return "";
  std::string text = "MuJoCo: " + std::to_string(warning_count) + (warning_count == 1 ? " warning: " : " warnings, the last: ") +
                     last_warning;
  warning_count = 0;
  last_warning.clear();
  return text;
}

namespace mujoco {

std::string ModelPath(const std::string& mjcf, const std::string& default_file) {
  return mjcf.empty() ? std::string(OCPBENCH_DATA_DIR) + "/" + default_file : mjcf;
}

std::shared_ptr<const mjModel> LoadModel(const std::string& path) {
  InstallWarningHandler();
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!m) throw std::runtime_error("MuJoCo cannot load '" + path + "': " + error);
  return std::shared_ptr<const mjModel>(m, ModelDeleter{});
}

void SetBodyMass(const mjModel& shared, int body, double mass, Workspace& w) {
  if (mass == w.mass) return;
  if (!(mass > 0.0)) throw InvalidProblemError("theta[0]", "the torso mass must be > 0");
  const double scale = mass / shared.body_mass[body];
  w.model->body_mass[body] = mass;
  for (int i = 0; i < 3; ++i) w.model->body_inertia[3 * body + i] = scale * shared.body_inertia[3 * body + i];
  w.mass = mass;
}

}  // namespace mujoco
}  // namespace ocp::tasks
#endif
