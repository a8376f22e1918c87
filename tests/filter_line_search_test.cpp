// The filter acceptance test shared by the SQP and multiple-shooting DDP (solvers/filter_line_search.h).
#include "filter_line_search.h"

#include <gtest/gtest.h>

namespace ocp {
namespace {

using Verdict = FilterLineSearch::Verdict;

TEST(FilterLineSearch, AFeasibleStartAllowsViolationsUpToItsHMax) {
  FilterLineSearch filter;
  filter.Reset(0.0);  // h_max = 1e4, h_min = 1e-4
  // From a nearly feasible point with a descent direction: f-type, Armijo on f.
  EXPECT_EQ(filter.Judge(10.0, 0.0, -1.0, 1.0, 9.0, 0.5), Verdict::kFType);
  EXPECT_EQ(filter.Judge(10.0, 0.0, -1.0, 1.0, 10.5, 0.5), Verdict::kRejected) << "no Armijo decrease";
  // From an infeasible point: h-type, a cut in h or in f by a margin of h.
  EXPECT_EQ(filter.Judge(10.0, 1.0, -1.0, 1.0, 11.0, 0.5), Verdict::kHType);
  EXPECT_EQ(filter.Judge(10.0, 1.0, -1.0, 1.0, 9.0, 9e3), Verdict::kHType) << "f falls, h below h_max";
  EXPECT_EQ(filter.Judge(10.0, 1.0, -1.0, 1.0, 9.0, 2e4), Verdict::kRejected) << "above h_max";
}

TEST(FilterLineSearch, AnAddedPointDominatesItsOwnCorner) {
  FilterLineSearch filter;
  filter.Reset(0.0);
  filter.Add(5.0, 2.0);
  EXPECT_EQ(filter.Judge(10.0, 3.0, -1.0, 1.0, 6.0, 2.5), Verdict::kRejected) << "worse in f and h than the entry";
  EXPECT_TRUE(filter.Acceptable(4.0, 2.5));
  EXPECT_FALSE(filter.Acceptable(6.0, 2.5));
}

// The SQP restarts (multipliers and filter) where a QP or line search fails at an infeasible
// iterate. Reset there had set h_max to 1e4 times that iterate's violation, so that every restart
// allowed larger violations: on the quadrotor with θ free the SQP then accepted defects of 5e4
// and failed in its QP after three restarts (numerical failure at J = 5619). Restart empties the
// filter and keeps h_max, as Ipopt fixes θ_max once; the SQP then converges there.
TEST(FilterLineSearch, ARestartKeepsTheStartsHMax) {
  FilterLineSearch filter;
  filter.Reset(0.0);
  filter.Add(5.0, 2.0);
  filter.Restart(100.0);
  EXPECT_TRUE(filter.Acceptable(6.0, 2.5)) << "the entries are gone";
  EXPECT_FALSE(filter.Acceptable(1.0, 2e4)) << "h_max is still the start's 1e4";
  filter.Reset(100.0);
  EXPECT_TRUE(filter.Acceptable(1.0, 2e4)) << "a reset at h = 100 has h_max = 1e6";
  filter.Reset(0.0);
  filter.Restart(5e3);  // an iterate near h_max: room above it, 10 h
  EXPECT_TRUE(filter.Acceptable(1.0, 2e4));
  EXPECT_FALSE(filter.Acceptable(1.0, 6e4));
}

}  // namespace
}  // namespace ocp
