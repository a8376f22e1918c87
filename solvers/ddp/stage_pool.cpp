#include "stage_pool.h"

namespace ocp::pddp {
namespace {
// Chunk `part` of `parts` over [0, n): as equal as integers allow.
void Chunk(int n, int parts, int part, int* begin, int* end) {
  *begin = static_cast<int>(static_cast<long>(n) * part / parts);
  *end = static_cast<int>(static_cast<long>(n) * (part + 1) / parts);
}
}  // namespace

StagePool::StagePool(int threads) {
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { WorkerLoop(i); });
}

StagePool::~StagePool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void StagePool::RunErased(int n, Trampoline call, void* context) {
  if (workers_.empty()) {
    call(context, 0, n);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    call_ = call;
    context_ = context;
    n_ = n;
    pending_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  start_.notify_all();
  int begin, end;
  Chunk(n, threads(), 0, &begin, &end);
  call(context, begin, end);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
}

void StagePool::WorkerLoop(int worker) {
  long seen = 0;
  for (;;) {
    Trampoline call;
    void* context;
    int n;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      call = call_;
      context = context_;
      n = n_;
    }
    int begin, end;
    Chunk(n, threads(), worker, &begin, &end);
    call(context, begin, end);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --pending_;
    }
    done_.notify_one();
  }
}

}  // namespace ocp::pddp
