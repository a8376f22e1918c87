#include "problems/sampled_window.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "ocp/problem.h"

namespace ocp::tasks {

std::vector<int> StagesPerSampleInterval(const std::vector<double>& times, int stages, double grid,
                                         const std::string& task) {
  const int intervals = static_cast<int>(times.size());
  for (int k = 0; k < intervals; ++k)
    if (!(times[k] > (k ? times[k - 1] : 0.0)))
      throw std::invalid_argument(task + ": sample times must increase from above 0");
  if (stages != 0 && stages < intervals)
    throw InvalidProblemError("horizon", task + " needs at least one stage per sample interval (" +
                                             std::to_string(intervals) + ")");
  std::vector<int> per_interval(intervals);
  std::vector<std::pair<double, int>> remainders;
  int assigned = 0;
  for (int k = 0; k < intervals; ++k) {
    const double length = times[k] - (k ? times[k - 1] : 0.0);
    const double share = stages ? stages * length / times.back() : length / grid;
    per_interval[k] = std::max(1, static_cast<int>(stages ? std::floor(share) : std::ceil(share)));
    remainders.emplace_back(share - per_interval[k], k);
    assigned += per_interval[k];
  }
  std::sort(remainders.rbegin(), remainders.rend());
  for (int r = 0; stages && assigned < stages; ++r, ++assigned) ++per_interval[remainders[r % intervals].second];
  for (int r = 0; stages && assigned > stages; ++r)  // the minimum of one stage overshot: take back
    if (per_interval[remainders[intervals - 1 - r % intervals].second] > 1) {
      --per_interval[remainders[intervals - 1 - r % intervals].second];
      --assigned;
    }
  return per_interval;
}

}  // namespace ocp::tasks
