// StagePool: a few worker threads, owned by one solve, that split a loop over stages with the
// calling thread. Per-stage derivative evaluations are independent (models are immutable and
// thread-safe; their scratch is per thread), so they can run on k threads; everything else in a
// DDP iteration stays on the calling thread. Nothing is allocated per Run: the workers wait on
// a condition variable between runs and take a plain function pointer and context.
#pragma once

#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace ocp::pddp {

class StagePool {
 public:
  // threads >= 1 in all, the caller included (1: no workers, Run calls the body inline).
  explicit StagePool(int threads);
  ~StagePool();
  StagePool(const StagePool&) = delete;
  StagePool& operator=(const StagePool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls body(begin, end) on consecutive chunks covering [0, n), one per thread, and returns
  // when all are done. The body must not throw.
  template <class Body>
  void Run(int n, Body& body) {
    RunErased(n, [](void* context, int begin, int end) { (*static_cast<Body*>(context))(begin, end); }, &body);
  }

 private:
  using Trampoline = void (*)(void* context, int begin, int end);
  void RunErased(int n, Trampoline call, void* context);
  void WorkerLoop(int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  long generation_ = 0;  // incremented by each Run; workers wait for a new one
  int pending_ = 0;      // workers still running the current generation
  bool stop_ = false;
  Trampoline call_ = nullptr;
  void* context_ = nullptr;
  int n_ = 0;
};

}  // namespace ocp::pddp
