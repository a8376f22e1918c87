#include "problems/sampled_window.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "ocp/problem.h"
#include "problems/data_file.h"

namespace ocp::tasks {

SampledData ReadSampledData(const std::string& path, const std::string& what, int species) {
  SampledData d;
  for (const DataRow& row : ReadDataRows(path, what)) {  // time,y1..yn
    if (static_cast<int>(row.fields.size()) != species + 1)
      throw std::runtime_error(path + ":" + std::to_string(row.line) + ": expected " + std::to_string(species + 1) + " fields");
    d.times.push_back(NumberField(row, 0, path));
    Vector y(species);
    for (int i = 0; i < species; ++i) y[i] = NumberField(row, i + 1, path);
    d.samples.push_back(y);
  }
  if (d.times.size() < 2 || d.times.front() != 0.0)
    throw std::runtime_error(path + ": expected y(0) at time 0 and at least one sample after it");
  d.initial_state = d.samples.front();
  d.times.erase(d.times.begin());
  d.samples.erase(d.samples.begin());
  return d;
}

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

void SetRateFitWeights(EstimationWindow& w, const Vector& initial_state, double process_weight, double arrival_weight,
                       const Vector& theta_guess) {
  const int nx = static_cast<int>(initial_state.size()), np = static_cast<int>(theta_guess.size());
  w.measurement_weight = Vector::Ones(nx);
  w.process_weight = Vector::Constant(nx, process_weight);
  w.arrival_state = initial_state;
  if (std::isinf(arrival_weight)) {
    w.arrival_weight = Vector::Zero(nx);
    w.x0_guess = initial_state;
    w.known_initial_states.resize(nx);
    for (int i = 0; i < nx; ++i) w.known_initial_states[i] = i;
  } else {
    w.arrival_weight = Vector::Constant(nx, arrival_weight);
  }
  w.theta_prior = Vector::Zero(np);
  w.theta_prior_weight = Vector::Zero(np);
  w.theta_bounds = Bounds::Box(Vector::Zero(np), Vector::Constant(np, INFINITY));
  w.theta_guess = theta_guess;
}

}  // namespace ocp::tasks
