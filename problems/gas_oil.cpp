#include "problems/gas_oil.h"

#include <cmath>
#include <stdexcept>

#include "problems/sampled_window.h"

#ifndef OCPBENCH_DATA_DIR
#define OCPBENCH_DATA_DIR "data"
#endif

namespace ocp::tasks {
namespace {

struct GasOilCracking {
  static constexpr int kNx = 2, kNu = 0, kNp = 3;  // no input
  template <class T>
  void operator()(const T* y, const T*, const T* p, T* ydot) const {
    const T y1_squared = y[0] * y[0];
    ydot[0] = -(p[0] + p[2]) * y1_squared;
    ydot[1] = p[0] * y1_squared - p[1] * y[1];
  }
};

}  // namespace

EstimationWindow MakeGasOilWindow(const std::string& csv_path, int stages, Integrator integrator) {
  const std::string path = csv_path.empty() ? std::string(OCPBENCH_DATA_DIR) + "/gas_oil.csv" : csv_path;
  const SampledData d = ReadSampledData(path, "gas-oil data", 2);
  const GasOilConstants c;
  EstimationWindow w = MakeSampledWindow("gas_oil", GasOilCracking{}, integrator, d.times, d.samples,
                                         StagesPerSampleInterval(d.times, stages, c.grid, "gas_oil"), 1.0);
  SetRateFitWeights(w, d.initial_state, c.process_weight, INFINITY, Vector::Zero(3));
  return w;
}

}  // namespace ocp::tasks
