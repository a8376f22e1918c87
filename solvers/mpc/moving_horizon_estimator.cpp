#include "mpc/moving_horizon_estimator.h"

#include <algorithm>

#include "ocp/timing.h"

namespace ocp {
namespace {

void Require(bool ok, const std::string& field, const std::string& why) {
  if (!ok) throw InvalidProblemError(field, why);
}

bool NonNegativeFinite(const Vector& v) { return v.allFinite() && (v.array() >= 0.0).all(); }

}  // namespace

MovingHorizonEstimator::MovingHorizonEstimator(std::shared_ptr<const DynamicsModel> model, Vector theta_initial,
                                               Vector y0, MovingHorizonEstimatorOptions options)
    : model_(std::move(model)), options_(std::move(options)), nx_(model_ ? model_->nx() : 0),
      nu_(model_ ? model_->nu() : 0), np_(model_ ? model_->np() : 0), theta_(std::move(theta_initial)),
      arrival_(options_.theta_arrival, std::max(np_, 0), options_.window) {
  const MovingHorizonEstimatorOptions& o = options_;
  Require(model_ != nullptr, "model", "a dynamics model is required");
  Require(o.window >= 1, "window", "must be >= 1");
  Require(o.min_window >= 1 && o.min_window <= o.window, "min_window", "must lie in [1, window]");
  Require(o.measurement_weight.size() == nx_ && NonNegativeFinite(o.measurement_weight), "measurement_weight",
          "size nx, finite and >= 0");
  Require(o.process_weight.size() == nx_ && NonNegativeFinite(o.process_weight), "process_weight",
          "size nx, finite and >= 0");
  Require(o.state_arrival_weight.size() == 0 ||
              (o.state_arrival_weight.size() == nx_ && NonNegativeFinite(o.state_arrival_weight)),
          "state_arrival_weight", "empty, or size nx, finite and >= 0");
  Require(o.theta_prior_weight.size() == np_ && NonNegativeFinite(o.theta_prior_weight), "theta_prior_weight",
          "size np, finite and >= 0");
  Require(theta_.size() == np_ && theta_.allFinite(), "theta_initial", "size np, finite");
  Require(o.theta_bounds.size() == 0 || o.theta_bounds.size() == np_, "theta_bounds", "empty or size np");
  Require(y0.size() == nx_ && y0.allFinite(), "y0", "size nx, finite (the first measurement)");
  std::string why;
  Require(o.solver.IsValid(&why), "solver", why);
  U_.resize(nu_, 0);
  Y_ = y0;
  state_ = y0;
}

void MovingHorizonEstimator::Push(const Vector& u, const Vector& y) {
  Require(u.size() == nu_ && u.allFinite(), "u", "size nu, finite");
  Require(y.size() == nx_, "y", "size nx");
  // Keep what the next window can use: H controls and H + 1 measurements.
  auto append = [](Matrix& m, const Vector& v, int limit) {
    const int cols = std::min<int>(m.cols() + 1, limit);
    Matrix next(v.size(), cols);
    next.leftCols(cols - 1) = m.rightCols(cols - 1);
    next.col(cols - 1) = v;
    m.swap(next);
  };
  append(U_, u, options_.window);
  append(Y_, y, options_.window + 1);
  ++step_;
  if (y.allFinite()) {
    state_ = y;
  } else {  // lost: the model's prediction from the last estimate
    Vector next(nx_);
    model_->Evaluate(state_, u, theta_, next);
    state_ = next;
  }
}

EstimationWindow MovingHorizonEstimator::MakeWindow(int h, Matrix* start, bool* warm_started) const {
  const int first = step_ - h;
  EstimationWindow w;
  w.name = options_.name;
  w.dynamics.assign(h, model_);
  w.controls = U_.rightCols(h);
  w.measurements = Y_.rightCols(h + 1);
  w.measured.assign(h + 1, true);
  for (int j = 0; j <= h; ++j)
    if (!w.measurements.col(j).allFinite()) {
      w.measured[j] = false;  // lost: left out (its column is ignored)
      w.measurements.col(j).setZero();
    }
  // The warm start: the previous solution from this window's first step on, then the model.
  const int offset = first - previous_first_;
  const bool overlaps = previous_first_ >= 0 && offset >= 0 && offset < previous_states_.cols();
  const bool warm = options_.warm_start && overlaps;
  *warm_started = warm;
  Matrix& X = *start;
  X.resize(nx_, h + 1);
  int filled = 0;
  if (warm) {
    filled = std::min<int>(previous_states_.cols() - offset, h + 1);
    X.leftCols(filled) = previous_states_.middleCols(offset, filled);
    for (int j = filled; j <= h; ++j) {
      Vector next(nx_);
      model_->Evaluate(X.col(j - 1), w.controls.col(j - 1), theta_, next);
      X.col(j) = next;
    }
  } else {  // the measurements; a lost one repeats the state before it
    for (int j = 0; j <= h; ++j) {
      if (w.measured[j]) X.col(j) = w.measurements.col(j);
      else if (j > 0) X.col(j) = X.col(j - 1);
      else {  // the first measurement lost: the first one seen
        int next = 1;
        while (next <= h && !w.measured[next]) ++next;
        X.col(0) = next <= h ? Vector(w.measurements.col(next)) : state_;
      }
    }
  }
  // x̄: only once stages have left (a growing window still holds all the data of the one before).
  const bool have_arrival = options_.state_arrival_weight.size() && overlaps && offset >= 1;
  w.arrival_state = have_arrival ? Vector(previous_states_.col(offset)) : Vector(X.col(0));
  w.arrival_weight = have_arrival ? options_.state_arrival_weight : Vector(Vector::Zero(nx_));
  w.measurement_weight = options_.measurement_weight;
  w.process_weight = options_.process_weight;
  w.theta_prior = theta_;
  w.theta_prior_weight = options_.theta_prior_weight;
  w.theta_prior_root = arrival_.Root();
  w.theta_bounds = options_.theta_bounds;
  w.theta_guess = theta_;
  w.x0_guess = X.col(0);
  return w;
}

const MheWindowReport& MovingHorizonEstimator::Estimate() {
  const auto start_time = Clock::now();
  MheWindowReport report;
  report.step = step_;
  const int h = std::min(options_.window, step_);
  if (h < options_.min_window) {
    report.reason = "too little history";
    last_report_ = std::move(report);
    return last_report_;
  }
  report.horizon = h;
  Matrix start;
  EstimationWindow w = MakeWindow(h, &start, &report.warm_started);
  const auto solve_start = Clock::now();
  const SolveReport fit = CeresEstimator(LeastSquaresForm(w), options_.solver).Solve(start, theta_);
  report.solve_ms = 1e3 * SecondsSince(solve_start);
  report.status = fit.status;
  report.reason = fit.reason;
  report.iterations = fit.iterations;
  report.initial_cost = fit.initial_cost;
  report.cost = fit.cost;
  if (fit.usable() && fit.theta.allFinite() && fit.states.allFinite()) {
    theta_ = fit.theta.head(np_);
    state_ = fit.states.col(h);
    previous_first_ = step_ - h;
    previous_states_ = fit.states;
    EstimationWindow data_only = w;  // the data's own information: no prior, no arrival cost
    data_only.theta_prior_weight.setZero();
    data_only.theta_prior_root.resize(0, 0);
    data_only.arrival_weight.setZero();
    const std::string note = arrival_.Update(step_, h, data_only, fit.states, theta_);
    report.arrival_note = note.empty() ? note : note.substr(0, note.size() - 2);  // without its "; "
    last_states_ = fit.states;
  } else if (fit.usable()) {
    report.status = SolveStatus::kNumericalFailure;
    report.reason = "non-finite estimate";
  }
  last_window_ = std::move(w);
  report.total_ms = 1e3 * SecondsSince(start_time);
  last_report_ = std::move(report);
  return last_report_;
}

}  // namespace ocp
