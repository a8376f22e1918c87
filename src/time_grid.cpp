#include "ocp/time_grid.h"

#include <cmath>
#include <string>

namespace ocp {

TimeGrid MakeTimeGrid(int horizon, double final_time, GridSpacing spacing) {
  if (horizon < 1) throw InvalidProblemError("horizon", "a time grid needs T >= 1, got " + std::to_string(horizon));
  if (!(std::isfinite(final_time) && final_time > 0.0))
    throw InvalidProblemError("final_time", "must be finite and > 0, got " + std::to_string(final_time));
  TimeGrid grid;
  grid.nodes.resize(horizon + 1);
  for (int k = 0; k <= horizon; ++k) {
    const double s = static_cast<double>(k) / horizon;
    grid.nodes[k] = spacing == GridSpacing::kGraded ? final_time * 0.5 * (1.0 - std::cos(M_PI * s)) : final_time * s;
  }
  grid.nodes.front() = 0.0;
  grid.nodes.back() = final_time;  // exactly, whatever the rounding of cos(π)
  return grid;
}

TimeGrid MakeTimeGrid(std::vector<double> nodes) {
  if (nodes.size() < 2) throw InvalidProblemError("time_grid", "needs at least two nodes (one stage)");
  for (size_t k = 0; k < nodes.size(); ++k) {
    if (!std::isfinite(nodes[k])) throw InvalidProblemError("time_grid[" + std::to_string(k) + "]", "is not finite");
    if (k > 0 && !(nodes[k] > nodes[k - 1]))
      throw InvalidProblemError("time_grid[" + std::to_string(k) + "]",
                                "must be greater than the node before it (" + std::to_string(nodes[k - 1]) + ")");
  }
  return TimeGrid{std::move(nodes)};
}

}  // namespace ocp
