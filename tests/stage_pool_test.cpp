// The derivative threads' pool (solvers/ddp/stage_pool.h): every stage of every run is visited
// exactly once whatever the number of threads, the loop length, and whether the workers are
// spinning or asleep when a run starts; a pool destroyed while its workers sleep joins them.
#include "ddp/stage_pool.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

namespace ocp::pddp {
namespace {

TEST(StagePool, EveryStageOnceInEveryRun) {
  for (const int threads : {1, 2, 3}) {
    StagePool pool(threads);
    ASSERT_EQ(pool.threads(), threads);
    std::vector<int> visits(300);
    for (int run = 0; run < 3000; ++run) {
      const int n = run % 301;  // 0 and 1 included (run inline)
      std::fill(visits.begin(), visits.end(), 0);
      auto body = [&](int begin, int end) {
        ASSERT_LE(0, begin);
        ASSERT_LE(begin, end);
        ASSERT_LE(end, n);
        for (int i = begin; i < end; ++i) ++visits[i];
      };
      pool.Run(n, body);
      for (int i = 0; i < n; ++i) ASSERT_EQ(visits[i], 1) << threads << " threads, run " << run << ", stage " << i;
      // Now and then a pause longer than the workers spin, so that the next run wakes them.
      if (run % 500 == 499) std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
  }
}

TEST(StagePool, DestroyedWhileItsWorkersSleep) {
  StagePool pool(3);
  int sum = 0;
  auto body = [&](int begin, int end) {
    for (int i = begin; i < end; ++i) __atomic_add_fetch(&sum, i, __ATOMIC_RELAXED);
  };
  pool.Run(100, body);
  EXPECT_EQ(sum, 4950);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));  // the workers are asleep now
}

}  // namespace
}  // namespace ocp::pddp
