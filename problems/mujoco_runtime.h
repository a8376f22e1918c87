// What the MuJoCo tasks share (internal to ocp_tasks, built only with OCP_HAVE_MUJOCO): loading a
// model with MuJoCo's warnings collected instead of logged, owning pointers, and one thread's
// private copy of a model with its data (MuJoCo's mjData is not shareable between threads).
#pragma once

#include <mujoco/mujoco.h>

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace ocp::tasks::mujoco {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// The project's data/<file> (OCPBENCH_DATA_DIR) when mjcf is empty, else mjcf itself.
std::string ModelPath(const std::string& mjcf, const std::string& default_file);

// Loads an MJCF file (throws std::runtime_error with MuJoCo's message), after installing the
// process-wide warning handler that TakeMujocoWarnings() reads.
std::shared_ptr<const mjModel> LoadModel(const std::string& path);

// A thread's copy of a shared model, with its data; `mass` is the torso mass it currently has.
struct Workspace {
  ModelPtr model;
  DataPtr data;
  double mass = -1.0;
};

// The workspaces of one model object, owned by it: a call leases one (a thread's private copy for
// the call's duration) and gives it back. Owned by the model rather than cached per thread by
// address, so that a model created where a destroyed one lived never sees the other's copy.
template <class W>
class WorkspacePool {
 public:
  explicit WorkspacePool(std::function<std::unique_ptr<W>()> make) : make_(std::move(make)) {}
  class Lease {
   public:
    Lease(WorkspacePool& pool, std::unique_ptr<W> w) : pool_(pool), w_(std::move(w)) {}
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    ~Lease() { pool_.Return(std::move(w_)); }
    W& operator*() const { return *w_; }
    W* operator->() const { return w_.get(); }

   private:
    WorkspacePool& pool_;
    std::unique_ptr<W> w_;
  };
  Lease Acquire() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        std::unique_ptr<W> w = std::move(free_.back());
        free_.pop_back();
        return Lease(*this, std::move(w));
      }
    }
    return Lease(*this, make_());  // one more thread than before: a new copy
  }

 private:
  void Return(std::unique_ptr<W> w) {
    const std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(w));
  }
  std::function<std::unique_ptr<W>()> make_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<W>> free_;
};

// Sets body `body`'s mass on w's copy, scaling its inertia in proportion (a denser body, same
// shape) from the shared model's values. Throws InvalidProblemError("theta[0]") unless mass > 0.
void SetBodyMass(const mjModel& shared, int body, double mass, Workspace& w);

}  // namespace ocp::tasks::mujoco
