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
  w.measurement_weight = Vector::Ones(2);
  w.process_weight = Vector::Constant(2, c.process_weight);
  w.arrival_state = d.initial_state;
  w.arrival_weight = Vector::Zero(2);
  w.x0_guess = d.initial_state;
  w.known_initial_states = {0, 1};
  w.theta_prior = Vector::Zero(3);
  w.theta_prior_weight = Vector::Zero(3);
  w.theta_bounds = Bounds::Box(Vector::Zero(3), Vector::Constant(3, INFINITY));
  w.theta_guess = Vector::Zero(3);
  return w;
}

}  // namespace ocp::tasks
