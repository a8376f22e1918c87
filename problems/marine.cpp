#include "problems/marine.h"

#include <cmath>

#include "problems/sampled_window.h"

#ifndef OCPBENCH_DATA_DIR
#define OCPBENCH_DATA_DIR "data"
#endif

namespace ocp::tasks {
namespace {

// θ = (g1..g7, m1..m8).
struct StagedPopulation {
  static constexpr int kNx = 8, kNu = 0, kNp = 15;  // no input
  template <class T>
  void operator()(const T* y, const T*, const T* p, T* ydot) const {
    const T* g = p;
    const T* m = p + 7;
    ydot[0] = -(m[0] + g[0]) * y[0];
    for (int i = 1; i < 7; ++i) ydot[i] = g[i - 1] * y[i - 1] - (m[i] + g[i]) * y[i];
    ydot[7] = g[6] * y[6] - m[7] * y[7];
  }
};

}  // namespace

EstimationWindow MakeMarineWindow(const std::string& csv_path, int stages, Integrator integrator) {
  const std::string path = csv_path.empty() ? std::string(OCPBENCH_DATA_DIR) + "/marine.csv" : csv_path;
  const MarineConstants c;
  SampledData d = ReadSampledData(path, "marine data", 8);
  d.initial_state /= c.count_unit;
  for (Vector& y : d.samples) y /= c.count_unit;
  EstimationWindow w = MakeSampledWindow("marine", StagedPopulation{}, integrator, d.times, d.samples,
                                         StagesPerSampleInterval(d.times, stages, c.grid, "marine"), 1.0);
  // x_0 is estimated: the first row is a measurement at stage 0, and the guess.
  SetRateFitWeights(w, d.initial_state, c.process_weight, 0.0, Vector::Zero(15));
  w.measurements.col(0) = d.initial_state;
  w.measured[0] = true;
  w.x0_guess = d.initial_state;
  return w;
}

}  // namespace ocp::tasks
