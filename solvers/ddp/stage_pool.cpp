#include "stage_pool.h"

#include <algorithm>
#include <chrono>

namespace ocp::pddp {
namespace {

// ticket_ = run (32 bits) | chunks (16) | next chunk (16): everything a claim compares, in one
// word, so that a claim on a finished run fails whatever the run's other fields say.
constexpr int kMaxChunks = 0xffff;
std::uint32_t RunOf(std::uint64_t t) { return static_cast<std::uint32_t>(t >> 32); }
int ChunksOf(std::uint64_t t) { return static_cast<int>((t >> 16) & 0xffff); }
int NextOf(std::uint64_t t) { return static_cast<int>(t & 0xffff); }
bool HasWork(std::uint64_t t) { return NextOf(t) < ChunksOf(t); }

// How long an idle worker spins before it sleeps: about the rest of a small model's DDP
// iteration (backward and forward passes), so that it is awake for the next derivative sweep;
// the same trade as OpenMP's active wait policy, bounded so that an idle solve sleeps.
constexpr std::chrono::microseconds kSpin(500);

}  // namespace

StagePool::StagePool(int threads) {
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { WorkerLoop(); });
}

StagePool::~StagePool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

bool StagePool::RunChunks() {
  std::uint64_t t = ticket_.load();
  while (HasWork(t) && !ticket_.compare_exchange_weak(t, t + 1)) {
  }
  if (!HasWork(t)) return false;
  for (;;) {  // t: the ticket this thread advanced, so chunk NextOf(t) is its own
    const int begin = NextOf(t) * chunk_;
    call_(context_, begin, std::min(n_, begin + chunk_));
    t = ticket_.load();
    while (HasWork(t) && !ticket_.compare_exchange_weak(t, t + 1)) {
    }
    if (!HasWork(t)) return true;
  }
}

void StagePool::RunErased(int n, Trampoline call, void* context) {
  if (workers_.empty() || n <= 1) {
    call(context, 0, n);
    return;
  }
  // A few chunks per thread: small enough that the threads even out, large enough that a
  // claim (one compare-and-swap) is negligible against a chunk.
  call_ = call;
  context_ = context;
  n_ = n;
  chunk_ = std::max({1, (n + 4 * threads() - 1) / (4 * threads()), (n + kMaxChunks - 1) / kMaxChunks});
  const int chunks = (n + chunk_ - 1) / chunk_;
  ++run_;
  ticket_.store((std::uint64_t(run_) << 32) | (std::uint64_t(chunks) << 16));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (sleeping_ > 0) wake_.notify_all();
  }
  RunChunks();
  // Every chunk is claimed; a worker still inside RunChunks finishes its chunk (or finds none).
  while (in_flight_.load() != 0) std::this_thread::yield();
}

void StagePool::WorkerLoop() {
  std::uint32_t seen = 0;  // the last run this worker took part in
  auto new_work = [&] {
    const std::uint64_t t = ticket_.load();
    return RunOf(t) != seen && HasWork(t);
  };
  for (;;) {
    const auto until = std::chrono::steady_clock::now() + kSpin;
    bool found = false;
    for (int spins = 0; !(found = new_work()) && !stop_; ++spins) {
      if ((spins & 63) == 63 && std::chrono::steady_clock::now() > until) break;
      std::this_thread::yield();
    }
    if (!found) {
      std::unique_lock<std::mutex> lock(mutex_);
      ++sleeping_;
      wake_.wait(lock, [&] { return stop_ || new_work(); });
      --sleeping_;
    }
    if (stop_) return;
    ++in_flight_;
    seen = RunOf(ticket_.load());
    RunChunks();
    --in_flight_;
  }
}

}  // namespace ocp::pddp
