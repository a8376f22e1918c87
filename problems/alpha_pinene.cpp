#include "problems/alpha_pinene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ocp/autodiff.h"
#include "problems/data_file.h"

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
  const int intervals = static_cast<int>(times.size());
  if (stages != 0 && stages < intervals)
    throw InvalidProblemError("horizon", "alpha_pinene needs at least one stage per sample interval (" +
                              std::to_string(intervals) + ")");
  // Stages per interval between samples: about c.grid minutes each by default; for a given
  // total, in proportion to the intervals' lengths (largest remainders), at least one each.
  std::vector<int> per_interval(intervals);
  std::vector<std::pair<double, int>> remainders;
  int assigned = 0;
  for (int k = 0; k < intervals; ++k) {
    const double length = times[k] - (k ? times[k - 1] : 0.0);
    const double share = stages ? stages * length / times.back() : length / c.grid;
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
  EstimationWindow w;
  w.name = "alpha_pinene";
  std::vector<int> sample_stage;
  double previous = 0.0;
  for (int k = 0; k < intervals; ++k) {
    const int n = per_interval[k];
    const auto f = MakeDiscretizedDynamics(PineneKinetics{}, integrator, (times[k] - previous) / n);
    for (int i = 0; i < n; ++i) w.dynamics.push_back(f);
    sample_stage.push_back(static_cast<int>(w.dynamics.size()));
    previous = times[k];
  }
  w.time_step = 60.0 * times.back() / static_cast<double>(w.dynamics.size());  // mean stage [s]
  const int H = static_cast<int>(w.dynamics.size());
  w.controls = Matrix::Zero(0, H);
  w.measurements = Matrix::Zero(5, H + 1);
  w.measured.assign(H + 1, false);
  for (size_t k = 0; k < times.size(); ++k) {
    w.measurements.col(sample_stage[k]) = samples[k];
    w.measured[sample_stage[k]] = true;
  }
  w.measurement_weight = Vector::Ones(5);
  w.process_weight = Vector::Constant(5, 1e4);
  w.arrival_state = (Vector(5) << 100.0, 0.0, 0.0, 0.0, 0.0).finished();
  w.arrival_weight = Vector::Constant(5, 1e4);
  w.theta_prior = Vector::Zero(5);
  w.theta_prior_weight = Vector::Zero(5);
  w.theta_bounds = Bounds::Box(Vector::Zero(5), Vector::Constant(5, INFINITY));
  w.theta_guess = Vector::Ones(5);
  return w;
}

}  // namespace ocp::tasks
