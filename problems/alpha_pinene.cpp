#include "problems/alpha_pinene.h"

#include <cmath>
#include <stdexcept>

#include "problems/data_file.h"
#include "problems/sampled_window.h"

#ifndef OCPBENCH_DATA_DIR
#define OCPBENCH_DATA_DIR "data"
#endif

namespace ocp::tasks {
namespace {

struct PineneKinetics {
  static constexpr int kNx = 5, kNu = 0, kNp = 5;  // no input
  template <class T>
  void operator()(const T* y, const T*, const T* p, T* ydot) const {
    T k[5];
    for (int i = 0; i < 5; ++i) k[i] = 1e-5 * p[i];  // θ in units of 1e-5 per minute
    ydot[0] = -(k[0] + k[1]) * y[0];
    ydot[1] = k[0] * y[0];
    ydot[2] = k[1] * y[0] - (k[2] + k[3]) * y[2] + k[4] * y[4];
    ydot[3] = k[2] * y[2];
    ydot[4] = k[3] * y[2] - k[4] * y[4];
  }
};

}  // namespace

EstimationWindow MakeAlphaPineneWindow(const std::string& csv_path, int stages, Integrator integrator) {
  const std::string path = csv_path.empty() ? std::string(OCPBENCH_DATA_DIR) + "/alpha_pinene.csv" : csv_path;
  std::vector<double> times;
  std::vector<Vector> samples;
  for (const DataRow& row : ReadDataRows(path, "alpha-pinene data")) {  // time,y1..y5
    if (row.fields.size() != 6) throw std::runtime_error(path + ":" + std::to_string(row.line) + ": expected 6 fields");
    std::vector<double> values;
    for (int column = 0; column < 6; ++column) values.push_back(NumberField(row, column, path));
    times.push_back(values[0]);
    samples.push_back(Eigen::Map<const Vector>(values.data() + 1, 5));
  }
  if (times.empty()) throw std::runtime_error(path + ": no data rows");

  const AlphaPineneConstants c;
  EstimationWindow w = MakeSampledWindow("alpha_pinene", PineneKinetics{}, integrator, times, samples,
                                         StagesPerSampleInterval(times, stages, c.grid, "alpha_pinene"), 60.0);
  SetRateFitWeights(w, (Vector(5) << 100.0, 0.0, 0.0, 0.0, 0.0).finished(), 1e4, 1e4, Vector::Ones(5));
  return w;
}

}  // namespace ocp::tasks
