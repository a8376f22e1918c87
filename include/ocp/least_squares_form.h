// LeastSquaresForm: moving-horizon / parameter estimation over a window of H stages.
//
// Known: controls u_0..u_{H-1} and measurements y_t = S x_t + noise at the measured stages (S
// selects states). Unknown: the parameters θ, the window's first state x_0 and the process noise
// w_t in x_{t+1} = F_t(x_t, u_t; θ) + w_t. The estimate minimises ½ of
//   Σ_t measured ‖W_y (y_t − S x_t)‖² + Σ_t ‖W_w w_t‖² + ‖W_0 (x_0 − x̄_0)‖² + ‖W_θ (θ − θ̄)‖²
// (W = R^{-1/2}, Q^{-1/2}, the arrival and prior weights; diagonal). A large W_w makes the model
// (nearly) exact: parameter estimation without process noise.
//
// The same window, compiled into:
//   * Ceres (solvers/ceres/): parameter blocks x_0..x_H and θ, residual blocks for the
//     measurements, the process noise x_{t+1} − F_t (= w_t), the arrival cost and the prior;
//   * the shooting form, ShootingProblem(): controls w_t (nu = nx), parameters θ' = (θ, x_0) with
//     x_0(θ') the last nx entries, so PDDP estimates θ and x_0 in one sweep — and, through the
//     TranscriptionForm of that problem, Ipopt and the SQP.
// The three share the dynamics models (and their autodiff derivatives) and the objective.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ocp/initial_state_model.h"
#include "ocp/problem.h"

namespace ocp {

struct EstimationWindow {
  std::string name = "estimation";
  // F_t for t = 0..H-1 (one model per stage; the same pointer repeated for a time-invariant model).
  std::vector<std::shared_ptr<const DynamicsModel>> dynamics;
  Matrix controls;                 // nu × H, applied (known)
  Matrix measurements;             // ny × (H + 1); columns of unmeasured stages are ignored
  std::vector<bool> measured;      // size H + 1; empty = every stage measured
  std::vector<int> measured_states;  // S: indices of the measured states; empty = all (ny = nx)
  Vector measurement_weight;       // W_y diagonal, size ny
  Vector process_weight;           // W_w diagonal, size nx
  Vector arrival_state;            // x̄_0, size nx
  Vector arrival_weight;           // W_0 diagonal, size nx (zeros: no arrival cost)
  Vector theta_prior;              // θ̄, size np
  Vector theta_prior_weight;       // W_θ diagonal, size np (zeros: no prior)
  // A prior with correlations, added to the diagonal one: ½‖R (θ − θ̄)‖², R np × np (RᵀR = the
  // information Π of θ̄), e.g. an MHE's arrival cost carried from earlier windows. Empty: none.
  Matrix theta_prior_root;
  Bounds theta_bounds;             // on θ (empty: unbounded)
  Vector theta_guess;              // starting θ, size np
  Vector x0_guess;                 // starting x_0, size nx (empty: x̄_0)
  // Components of x_0 that are known rather than estimated (e.g. a position set by the
  // experiment), held at x0_guess's values (which must be given then) by every form: Ceres
  // keeps them constant, the shooting form bounds θ' there to lower = upper. Indices, each once.
  std::vector<int> known_initial_states;
  double time_step = 0.0;          // seconds per stage, for plots and reports (0: untimed)
  // Where every solver starts (LeastSquaresForm::StartStates): false, the rollout of the x_0
  // guess under θ guess with w = 0; true, the measurements — the measured components at the
  // measured stages, linearly interpolated between them, the rest from the rollout — which is
  // what unstable or stiff models need: their rollout from a wrong θ leaves the data at once.
  // The shooting form starts with w_t = x̃_{t+1} − F_t(x̃_t; θ guess), so that its rollout is that
  // trajectory too; single shooting (no w) takes its x_0.
  bool start_from_measurements = false;
};

// Checks sizes and finiteness; throws InvalidProblemError naming the field (e.g.
// "measurements[3][12]" for a non-finite value, "measurement_weight" for a size mismatch).
void ValidateEstimationWindow(const EstimationWindow& window);

// x_0(θ') = the last nx entries of θ' (np' entries): the first state of an estimation window
// carried as a parameter (used by ShootingProblem and by joint estimation-and-planning problems).
std::shared_ptr<const InitialStateModel> MakeTrailingInitialState(int nx, int np);

class LeastSquaresForm {
 public:
  explicit LeastSquaresForm(EstimationWindow window);  // validates
  const EstimationWindow& window() const { return window_; }
  int horizon() const { return static_cast<int>(window_.dynamics.size()); }
  int nx() const { return nx_; }
  int nu() const { return nu_; }
  int np() const { return np_; }
  int ny() const { return static_cast<int>(selection_.size()); }
  const std::vector<int>& selection() const { return selection_; }
  bool measured(int t) const { return window_.measured.empty() || window_.measured[t]; }

  // ½ of the sum of squares above at states X (nx × (H+1)) and θ; w_t = x_{t+1} − F_t.
  double Objective(const Matrix& X, const ConstVectorRef& theta) const;
  // The states of x_0 rolled out with w = 0.
  Matrix Rollout(const ConstVectorRef& x0, const ConstVectorRef& theta) const;
  // The states every solver starts from (see EstimationWindow::start_from_measurements).
  Matrix StartStates() const;
  // The information the window holds about θ at (X, θ): the Gauss-Newton Hessian JᵀJ of the
  // residuals above (priors and arrival cost included) with the states eliminated, i.e. the
  // inverse of θ's marginal covariance — what a moving-horizon estimator carries into its next
  // window's arrival cost. np × np. JᵀJ is block-tridiagonal in the states with a θ border: they
  // are eliminated in time order, O(H nx³); the Jacobians are the models' own.
  Matrix ThetaInformation(const Matrix& X, const ConstVectorRef& theta) const;

  // The shooting-form problem (see the file comment): θ' = (θ, x_0), u = w.
  Problem ShootingProblem() const;
  // θ' = (θ, x_0) → (θ, x_0), and the states of a solution of ShootingProblem (its X).
  Vector ThetaOf(const ConstVectorRef& theta_prime) const { return theta_prime.head(np_); }
  Vector InitialStateOf(const ConstVectorRef& theta_prime) const { return theta_prime.tail(nx_); }

 private:
  Matrix MeasuredStartStates() const;  // StartStates before the known components of x_0 are set
  EstimationWindow window_;
  int nx_ = 0, nu_ = 0, np_ = 0;
  std::vector<int> selection_;
};

}  // namespace ocp
