#include "problems/methanol.h"

#include <cmath>

#include "problems/sampled_window.h"

#ifndef OCPBENCH_DATA_DIR
#define OCPBENCH_DATA_DIR "data"
#endif

namespace ocp::tasks {
namespace {

struct MethanolKinetics {
  static constexpr int kNx = 3, kNu = 0, kNp = 5;  // no input
  template <class T>
  void operator()(const T* y, const T*, const T* p, T* ydot) const {
    const T d = (p[1] + p[4]) * y[0] + y[1];
    ydot[0] = -(2.0 * p[1] - p[0] * y[1] / d + p[2] + p[3]) * y[0];
    ydot[1] = p[0] * y[0] * (p[1] * y[0] - y[1]) / d + p[2] * y[0];
    ydot[2] = p[0] * y[0] * (y[1] + p[4] * y[0]) / d + p[3] * y[0];
  }
};

}  // namespace

EstimationWindow MakeMethanolWindow(const std::string& csv_path, int stages, Integrator integrator) {
  const std::string path = csv_path.empty() ? std::string(OCPBENCH_DATA_DIR) + "/methanol.csv" : csv_path;
  const SampledData d = ReadSampledData(path, "methanol data", 3);
  const MethanolConstants c;
  EstimationWindow w = MakeSampledWindow("methanol", MethanolKinetics{}, integrator, d.times, d.samples,
                                         StagesPerSampleInterval(d.times, stages, c.grid, "methanol"), 1.0);
  SetRateFitWeights(w, d.initial_state, c.process_weight, INFINITY, Vector::Ones(5));
  return w;
}

}  // namespace ocp::tasks
