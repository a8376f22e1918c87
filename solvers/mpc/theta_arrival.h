// θ's arrival cost in moving-horizon estimation: the information about θ carried by the data
// that has left the window, as the prior ½(θ − θ̂)ᵀΠ(θ − θ̂) of the next window.
//
// After each fit of a full window (H stages), the window's own information about θ
// (LeastSquaresForm::ThetaInformation, priors left out) is split evenly over its H stages and the
// share of the stage that leaves is added: Π ← λ(Π + Π_window / H), λ = forgetting, so that a θ
// that changes (a payload drop) is followed within ~1/(1 − λ) windows. Without it, a window that
// carries no excitation (a balanced pole) fits the noise. A change of θ is detected when a
// window's data cost exceeds change_detection_ratio × the running mean of the earlier ones
// (+1e-9): Π is dropped then, and windows holding data from both sides of the change add none.
// Used by the moving-horizon estimator and by the closed loop's joint PDDP.
#pragma once

#include <string>

#include "ocp/least_squares_form.h"

namespace ocp {

struct ThetaArrivalOptions {
  bool carry = true;                    // false: Π stays 0 (every window on its own)
  double forgetting = 0.98;             // λ ∈ (0, 1]
  double change_detection_ratio = 4.0;  // > 1
  bool IsValid(std::string* why) const;
};

class ThetaArrival {
 public:
  // np: θ's size; window: H, the full window's length (shorter, growing windows add nothing:
  // no stage has left them yet).
  ThetaArrival(ThetaArrivalOptions options, int np, int window);
  const Matrix& information() const { return information_; }  // Π, np × np
  // A root R with RᵀR = Π (EstimationWindow::theta_prior_root); empty while Π = 0.
  Matrix Root() const;
  // After step k's fit of a window of h stages: data_window holds its data and models with no
  // prior and no arrival cost, (states, theta) the fit. Returns an empty string, or why Π was
  // left as it was (e.g. a model Jacobian that is not finite there), ending in "; ".
  std::string Update(int k, int h, const EstimationWindow& data_window, const Matrix& states, const Vector& theta);

 private:
  void Accumulate(int k, int h, const EstimationWindow& data_window, const Matrix& states, const Vector& theta);

  ThetaArrivalOptions options_;
  int window_;
  Matrix information_;        // Π
  double typical_fit_ = -1;   // running mean of the windows' data cost (−1: none yet)
  int resumes_ = 0;           // after a detected change, the first step whose window has passed it
};

}  // namespace ocp
