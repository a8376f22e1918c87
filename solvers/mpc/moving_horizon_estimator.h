// Moving-horizon estimation of (θ, x) with Ceres, as a reusable sliding window.
//
// The estimator is fed the applied controls and the measurements one step at a time. At step k
// it fits the last h = min(H, k) steps (from min_window on; before that θ̂ stays the initial
// belief) by the full-state least-squares window of least_squares_form.h:
//   ½ Σ_t ‖W_y (y_t − x_t)‖² + ½ Σ_t ‖W_w (x_{t+1} − F(x_t, u_t; θ))‖²
//   + ½ ‖W_0 (x_{k−h} − x̄)‖² + ½ ‖W_θ (θ − θ̂)‖² + ½ (θ − θ̂)ᵀ Π (θ − θ̂),
// where x̄ is the previous window's (smoothed) estimate of the new window's first state (once the
// window slides: a growing window still holds all the earlier data, and has no such term) and Π
// the information of the data that has left the window (theta_arrival.h).
//
// Warm start (the default): the previous window's solution shifted by the stage that left, its
// last state propagated one step through the model under θ̂; the cold start is the measurements.
// Both reach the same minimum of the same window (tested); the warm start begins at a far lower
// cost (the measurements' noise makes large process residuals), which matters most under a small
// iteration budget; with Ceres' default tight tolerances the end game sets the iteration count. A lost (non-finite) measurement is left out of the windows that hold it.
// A failed window keeps the last good estimate; its report says why.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ceres/ceres_estimator.h"
#include "mpc/theta_arrival.h"
#include "ocp/dynamics_model.h"
#include "ocp/least_squares_form.h"

namespace ocp {

struct MovingHorizonEstimatorOptions {
  int window = 20;                 // H
  int min_window = 5;              // estimate only from this many steps of history on
  Vector measurement_weight;       // W_y, size nx (every state measured)
  Vector process_weight;           // W_w, size nx
  // W_0, size nx, on the window's first state against the previous window's estimate of it;
  // empty: no arrival cost on the state (the window's first measurement alone anchors it).
  // Measured on the closed-loop cart-pole scenarios (every state measured): W_0 = W_y changed
  // little under noise (θ within 3.3 % instead of 3.4 %) and slowed the recovery from a payload
  // drop (28 % error over the second half instead of 0.03 %: the estimate made under the old θ
  // holds the state), so the scenarios leave it empty.
  Vector state_arrival_weight;
  Vector theta_prior_weight;       // W_θ, size np, towards the previous estimate
  Bounds theta_bounds;             // empty: unbounded
  ThetaArrivalOptions theta_arrival;
  bool warm_start = true;          // false: every window starts from its measurements
  std::string name = "mhe";        // the windows' name
  CeresEstimatorOptions solver;
};

// One window's outcome.
struct MheWindowReport {
  int step = 0;                // k: the window ends at the measurement y_k
  int horizon = 0;             // h (0: not estimated at this step, too little history)
  bool warm_started = false;
  SolveStatus status = SolveStatus::kNotRun;
  std::string reason;          // the solver's reason
  std::string arrival_note;    // why θ's arrival cost was left as it was (empty: updated or not due)
  int iterations = 0;          // Ceres iterations
  double initial_cost = 0.0;   // the window's objective where the solve started
  double cost = 0.0;           // the window's objective at its solution
  double solve_ms = 0.0;       // Ceres' solve
  double total_ms = 0.0;       // the whole window: setup, solve and the arrival-cost update
};

class MovingHorizonEstimator {
 public:
  // Throws InvalidProblemError naming the field of a bad option or size.
  MovingHorizonEstimator(std::shared_ptr<const DynamicsModel> model, Vector theta_initial, Vector y0,
                         MovingHorizonEstimatorOptions options);

  // The control applied at step k and the measurement y_{k+1} that followed (non-finite: lost).
  void Push(const Vector& u, const Vector& y);
  // Fits the current window (see the file comment) and returns its report (valid until the next
  // call); on success θ̂ and x̂ are the window's, else they keep their last good values.
  const MheWindowReport& Estimate();

  int step() const { return step_; }                     // k: measurements y_0..y_k received
  const Vector& theta() const { return theta_; }         // θ̂
  // x̂_k, the estimate of the latest state: the last window's, or (before any) the model's
  // prediction from the last estimate when y_k is lost, else y_k.
  const Vector& state() const { return state_; }
  const ThetaArrival& theta_arrival() const { return arrival_; }
  // The last window as it was solved, and its solution's states (nx × (h + 1)).
  const EstimationWindow& last_window() const { return last_window_; }
  const Matrix& last_states() const { return last_states_; }
  // The last Estimate()'s report (one only: a long-running estimator keeps no history; the
  // caller records what it needs).
  const MheWindowReport& last_report() const { return last_report_; }

 private:
  // The window of the last h steps and its start states; whether they are the previous solution's.
  EstimationWindow MakeWindow(int h, Matrix* start, bool* warm_started) const;

  std::shared_ptr<const DynamicsModel> model_;
  MovingHorizonEstimatorOptions options_;
  int nx_, nu_, np_;
  int step_ = 0;
  Matrix U_, Y_;              // controls u_0..u_{k−1} and measurements y_0..y_k received
  Vector theta_, state_;
  ThetaArrival arrival_;
  // The previous solved window: its first step and states, for the warm start and x̄.
  int previous_first_ = -1;
  Matrix previous_states_;
  EstimationWindow last_window_;
  Matrix last_states_;
  MheWindowReport last_report_;
};

}  // namespace ocp
