// No heap allocation inside a PDDP iteration: a solve that runs more iterations must not
// allocate more (the workspace is sized once, before the first iteration). Counts every call of
// malloc/calloc/realloc in the process (Eigen allocates with malloc, operator new ends in malloc)
// by interposing glibc's allocator. AddressSanitizer owns malloc itself, so under it the count
// is unavailable and the test is skipped.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "ddp/pddp_solver.h"
#include "problems/registry.h"

#if defined(__SANITIZE_ADDRESS__)
#define OCP_COUNT_ALLOCATIONS 0
#else
#define OCP_COUNT_ALLOCATIONS 1
#endif

namespace {
std::atomic<long> allocations{0};
}  // namespace

#if OCP_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void __libc_free(void* p);
void* malloc(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
}
#endif

namespace ocp {
namespace {

long AllocationsOfSolve(const Problem& problem, PddpOptions options, int iterations, SolveReport* report) {
  options.max_iterations = iterations;
  options.gradient_tolerance = 0.0;  // run exactly `iterations` iterations
  options.cost_tolerance = 0.0;
  PddpSolver solver(problem, options);
  const long before = allocations.load();
  *report = solver.Solve();
  return allocations.load() - before;
}

struct AllocationCase {
  std::string task;
  bool optimize_parameters;
  PddpOptions::SecondOrder order;
};
void PrintTo(const AllocationCase& c, std::ostream* os) { *os << c.task << (c.optimize_parameters ? "/pddp" : "/ddp"); }

class PddpAllocations : public ::testing::TestWithParam<AllocationCase> {};

TEST_P(PddpAllocations, IterationsDoNotAllocate) {
  if (!OCP_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is unavailable under AddressSanitizer";
  const AllocationCase c = GetParam();
  const Problem problem = tasks::FindTask(c.task).make({});
  PddpOptions options;
  options.optimize_parameters = c.optimize_parameters;
  options.second_order = c.order;
  SolveReport short_run, long_run;
  // Per-thread buffers (the derivative tape, default-method scratch) grow on a thread's first
  // evaluations and are reused afterwards: one solve first, so they are in place.
  AllocationsOfSolve(problem, options, 2, &short_run);
  const long few = AllocationsOfSolve(problem, options, 2, &short_run);
  const long many = AllocationsOfSolve(problem, options, 6, &long_run);
  ASSERT_EQ(short_run.status, SolveStatus::kMaxIterations) << short_run.FullReport();
  ASSERT_EQ(long_run.status, SolveStatus::kMaxIterations) << long_run.FullReport();
  EXPECT_GT(few, 0) << "the counter sees no allocation at all: the interposition is not working";
  EXPECT_EQ(many, few) << "allocations: " << few << " for 2 iterations, " << many << " for 6";
}

INSTANTIATE_TEST_SUITE_P(
    Tasks, PddpAllocations,
    ::testing::Values(AllocationCase{"pendulum", false, PddpOptions::SecondOrder::kFull},
                      AllocationCase{"cartpole", true, PddpOptions::SecondOrder::kFull},
                      AllocationCase{"quadrotor", false, PddpOptions::SecondOrder::kGaussNewton},
                      AllocationCase{"quadrotor", true, PddpOptions::SecondOrder::kFull}),
    [](const auto& info) {
      return info.param.task + (info.param.optimize_parameters ? "_pddp" : "_ddp") +
             (info.param.order == PddpOptions::SecondOrder::kFull ? "" : "_gn");
    });

}  // namespace
}  // namespace ocp
