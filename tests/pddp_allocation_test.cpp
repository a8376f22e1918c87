// No heap allocation inside a PDDP iteration: between its accepted iterations a solve must not
// allocate (the workspace is sized once, before the first iteration). Counts every call of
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

// Allocations counted at each accepted iteration's callback of one solve (a fixed array: the
// callback itself allocates nothing). What a solve allocates before its first iteration and in
// its final report (the reason's text) is outside the window.
struct AllocationTrace {
  static constexpr int kCapacity = 64;
  long count[kCapacity] = {};
  int iteration[kCapacity] = {};
  int size = 0;
};

SolveReport TracedSolve(const Problem& problem, PddpOptions options, int iterations, AllocationTrace* trace) {
  options.max_iterations = iterations;
  options.gradient_tolerance = 0.0;  // run exactly `iterations` iterations
  options.cost_tolerance = 0.0;
  options.iteration_callback = [trace](int it, double, const Vector&) {
    if (trace->size < AllocationTrace::kCapacity) {
      trace->count[trace->size] = allocations.load();
      trace->iteration[trace->size++] = it;
    }
  };
  return PddpSolver(problem, options).Solve();
}

struct AllocationCase {
  std::string task;
  bool optimize_parameters;
  PddpOptions::SecondOrder order;
  bool takes_gauss_newton_steps;  // full second order here compares with Gauss-Newton steps early on
  bool multiple_linear = false;   // multiple shooting with the linear update: the bounded LQ step's extra passes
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
  options.multiple_shooting = options.linear_update = c.multiple_linear;
  // Per-thread buffers (the derivative tape, default-method scratch) grow on a thread's first
  // evaluations and are reused afterwards: one solve first, so they are in place.
  AllocationTrace warm_up, trace;
  TracedSolve(problem, options, 2, &warm_up);
  const long before = allocations.load();
  const SolveReport r = TracedSolve(problem, options, 12, &trace);
  ASSERT_EQ(r.status, SolveStatus::kMaxIterations) << r.FullReport();
  ASSERT_GE(trace.size, 6) << "too few accepted iterations to compare";
  EXPECT_GT(allocations.load() - before, 0) << "the counter sees no allocation at all: the interposition is not working";
  if (c.takes_gauss_newton_steps) {
    EXPECT_GT(r.fallback_iterations, 0) << "the comparison path was not exercised";
  }
  if (c.multiple_linear) {
    EXPECT_NE(r.reason.find("corrected active set"), std::string::npos) << "the active-set passes were not exercised";
  }
  EXPECT_EQ(trace.count[trace.size - 1], trace.count[0])
      << "allocations between accepted iterations " << trace.iteration[0] << " and " << trace.iteration[trace.size - 1];
}

INSTANTIATE_TEST_SUITE_P(
    Tasks, PddpAllocations,
    ::testing::Values(AllocationCase{"pendulum", false, PddpOptions::SecondOrder::kFull, false},
                      AllocationCase{"cartpole", true, PddpOptions::SecondOrder::kFull, true},
                      AllocationCase{"quadrotor", false, PddpOptions::SecondOrder::kGaussNewton, false},
                      AllocationCase{"quadrotor", true, PddpOptions::SecondOrder::kFull, false},
                      AllocationCase{"cartpole", false, PddpOptions::SecondOrder::kGaussNewton, false, true}),
    [](const auto& info) {
      return info.param.task + (info.param.optimize_parameters ? "_pddp" : "_ddp") +
             (info.param.order == PddpOptions::SecondOrder::kFull ? "" : "_gn") + (info.param.multiple_linear ? "_ms" : "");
    });

}  // namespace
}  // namespace ocp
