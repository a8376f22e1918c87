// StagePool: a few worker threads, owned by one solve, that split a loop over stages with the
// calling thread. Per-stage derivative evaluations are independent (models are immutable and
// thread-safe; their scratch is per thread), so they can run on k threads; everything else in a
// DDP iteration stays on the calling thread. Nothing is allocated per Run.
//
// The loop is cut into small chunks that the threads claim one at a time, the caller included,
// so a worker that wakes late takes fewer chunks instead of delaying the run: a Run is never
// much slower than the loop on one thread. (Measured before, with one fixed chunk per thread:
// the worker's wake-up through a condition variable cost about as much as the cart-pole's whole
// derivative sweep, 0.4 µs per stage, and its DDP ran slower on two threads than on one.)
// Between runs a worker spins briefly on the run counter, then sleeps on a condition variable.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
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

  // Calls body(begin, end) on consecutive chunks covering [0, n), each chunk once, on any of the
  // threads, and returns when all are done. The body must not throw.
  template <class Body>
  void Run(int n, Body& body) {
    RunErased(n, [](void* context, int begin, int end) { (*static_cast<Body*>(context))(begin, end); }, &body);
  }

 private:
  using Trampoline = void (*)(void* context, int begin, int end);
  void RunErased(int n, Trampoline call, void* context);
  // Claims and runs chunks of the current run until none is left; false if it found none.
  bool RunChunks();
  void WorkerLoop();

  std::vector<std::thread> workers_;
  // The current run: its number in the high 32 bits of ticket_, the next unclaimed chunk in the
  // low 32. The run's fields below are written before ticket_ is published and read only by a
  // thread that claimed one of its chunks (the caller does not rewrite them while a claimed
  // chunk runs: it waits for in_flight_ to drop to 0 first).
  std::atomic<std::uint64_t> ticket_{0};
  std::atomic<int> in_flight_{0};  // threads inside RunChunks
  std::uint32_t run_ = 0;          // the caller's run counter
  Trampoline call_ = nullptr;
  void* context_ = nullptr;
  int n_ = 0, chunk_ = 1;

  std::mutex mutex_;               // for sleeping workers only
  std::condition_variable wake_;
  int sleeping_ = 0;               // workers waiting on wake_ (under mutex_)
  std::atomic<bool> stop_{false};
};

}  // namespace ocp::pddp
