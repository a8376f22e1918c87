#pragma once
// μ's update after an accepted step of the DDP family: Crocoddyl's rule (less μ after a long
// step, more after a very short one) with a factor refined where μ two-cycles.

#include <algorithm>
#include <cmath>

namespace ocp::pddp {

class RegularizationSchedule {
 public:
  // factor: regularization_factor; min_factor: the least factor refinement reaches (= factor:
  // never refined); decrease_step / increase_step: the rule's thresholds on the step ε.
  RegularizationSchedule(double factor, double min_factor, double min_mu, double max_mu, double decrease_step,
                         double increase_step)
      : full_factor_(factor), min_factor_(min_factor), min_mu_(min_mu), max_mu_(max_mu),
        decrease_step_(decrease_step), increase_step_(increase_step), factor_(factor) {}

  // After a step ε was accepted at μ = mu: the rule's move, by the current factor.
  void AfterAcceptedStep(double step, double& mu) {
    if (step > decrease_step_) {
      Record(-1);
      mu /= factor_;
      if (mu < min_mu_) mu = 0.0;
    } else if (step <= increase_step_) {
      Record(+1);
      mu = std::min(std::max(mu * factor_, min_mu_), max_mu_);
    }
  }
  // μ was raised elsewhere (a rejected step): the direction counts, the move was the caller's.
  void NoteIncrease() { Record(+1); }
  void Reset() {
    factor_ = full_factor_;
    last_direction_ = 0;
  }
  double factor() const { return factor_; }

 private:
  // A reversal (up right after down, or down right after up) says that neither rung fits: the
  // factor's square root halves the gap in log μ, so a two-cycle between two rungs closes onto
  // a μ between them instead of repeating (the case that prompted it: lift_cruise's
  // Gauss-Newton AL with theta_curvature alternated 1e2 ↔ 1e3 for ~700 iterations; its slow
  // phase stays, see PddpOptions::min_regularization_factor). Two moves the same way say that
  // μ is travelling, not hunting: the full factor again.
  void Record(int direction) {
    if (last_direction_ != 0 && direction != last_direction_) {
      factor_ = std::max(std::sqrt(factor_), min_factor_);
    } else if (direction == last_direction_) {
      factor_ = full_factor_;
    }
    last_direction_ = direction;
  }

  double full_factor_, min_factor_, min_mu_, max_mu_, decrease_step_, increase_step_;
  double factor_;
  int last_direction_ = 0;
};

}  // namespace ocp::pddp
