// Estimation windows for kinetics fits (COPS' alpha-pinene and gas-oil problems): an ODE
// y' = f(y; θ) without inputs, sampled at a few times 0 < t_1 < … < t_K, discretised on a grid
// that puts a stage boundary at every sample time.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ocp/autodiff.h"
#include "ocp/integrator.h"
#include "ocp/least_squares_form.h"

namespace ocp::tasks {

// Stages per interval between samples (the first interval starts at 0): stages = 0, about
// `grid` time units each (rounded up); otherwise exactly `stages` in all, shared in proportion
// to the intervals' lengths (largest remainders), at least one each. Throws InvalidProblemError
// ("horizon") if stages is below the number of intervals, and std::invalid_argument if the
// times do not increase from above 0.
std::vector<int> StagesPerSampleInterval(const std::vector<double>& times, int stages, double grid,
                                         const std::string& task);

// A data table "time,y1,...,yn" whose first row is y(0) at time 0 (comments as in data_file.h):
// the sample times after 0, the samples, and y(0). Throws std::runtime_error naming the file and
// line on a missing or malformed file (`what` names the data in the message).
struct SampledData {
  std::vector<double> times;    // t_1 < ... < t_K, all > 0
  std::vector<Vector> samples;  // y(t_k)
  Vector initial_state;         // y(0)
};
SampledData ReadSampledData(const std::string& path, const std::string& what, int species);

// The window's dynamics, time step and measurements: `per_interval[k]` stages of equal length in
// interval k, every state measured at the sample stages and nowhere else, no controls.
// seconds_per_unit converts the data's time unit for EstimationWindow::time_step. The caller
// sets the weights, the arrival and θ.
template <class ContinuousModel>
EstimationWindow MakeSampledWindow(std::string name, const ContinuousModel& model, Integrator integrator,
                                   const std::vector<double>& times, const std::vector<Vector>& samples,
                                   const std::vector<int>& per_interval, double seconds_per_unit) {
  EstimationWindow w;
  w.name = std::move(name);
  std::vector<int> sample_stage;
  double previous = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const int n = per_interval[k];
    const auto f = MakeDiscretizedDynamics(model, integrator, (times[k] - previous) / n);
    for (int i = 0; i < n; ++i) w.dynamics.push_back(f);
    sample_stage.push_back(static_cast<int>(w.dynamics.size()));
    previous = times[k];
  }
  const int H = static_cast<int>(w.dynamics.size());
  const int nx = ContinuousModel::kNx;
  w.time_step = seconds_per_unit * times.back() / H;  // mean stage [s]
  w.controls = Matrix::Zero(0, H);
  w.measurements = Matrix::Zero(nx, H + 1);
  w.measured.assign(H + 1, false);
  for (std::size_t k = 0; k < times.size(); ++k) {
    w.measurements.col(sample_stage[k]) = samples[k];
    w.measured[sample_stage[k]] = true;
  }
  return w;
}

// The rest of a rate-constant fit: every state measured with W_y = 1, the model exact up to
// W_w = process_weight, y(0) = initial_state known exactly (arrival_weight = ∞: every form holds
// it, EstimationWindow::known_initial_states) or pinned by that arrival weight, θ ≥ 0 with no
// prior, starting from theta_guess.
void SetRateFitWeights(EstimationWindow& w, const Vector& initial_state, double process_weight, double arrival_weight,
                       const Vector& theta_guess);

}  // namespace ocp::tasks
