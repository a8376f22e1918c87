// Time grids: the stage start times t_0 = 0 < t_1 < ... < t_T = t_f of a continuous-time task,
// uniform, graded (fine near both ends, where boundary layers and switching usually sit, coarse
// in the middle) or given as a list. Stages built on a grid (time_varying.h) take their own step
// h_k = t_{k+1} − t_k and their own start time.
#pragma once

#include <vector>

#include "ocp/types.h"

namespace ocp {

struct TimeGrid {
  std::vector<double> nodes;  // t_0..t_T, strictly increasing, finite

  int horizon() const { return static_cast<int>(nodes.size()) - 1; }
  double start(int k) const { return nodes[k]; }
  double step(int k) const { return nodes[k + 1] - nodes[k]; }
  double final_time() const { return nodes.back(); }
};

enum class GridSpacing {
  kUniform,  // h = t_f / T
  kGraded,   // Chebyshev–Lobatto nodes t_k = t_f (1 − cos(π k / T)) / 2: the end steps π/(2T) times the middle one
};

// T stages over [0, t_f]. Throws InvalidProblemError("horizon" / "final_time", ...) for T < 1 or
// t_f not finite and > 0.
TimeGrid MakeTimeGrid(int horizon, double final_time, GridSpacing spacing = GridSpacing::kUniform);
// The grid of the given nodes. Throws InvalidProblemError("time_grid[k]", ...) unless there are
// at least two, all finite and strictly increasing.
TimeGrid MakeTimeGrid(std::vector<double> nodes);

}  // namespace ocp
