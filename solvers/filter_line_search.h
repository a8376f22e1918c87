// The filter acceptance test of Wächter & Biegler (2006), the rule Ipopt uses, shared by the
// SQP and the multiple-shooting DDP family. A point is a pair (f, h): the objective and the
// constraint violation h = ‖c‖₁ (the SQP's constraints, or the shooting gaps). A trial must not
// be dominated by the filter; it must either decrease f by Armijo when the step is a descent
// direction and the iterate is nearly feasible (f-type step), or cut h or f by a margin of h
// (h-type step, which adds the current point to the filter). Unlike a penalty merit, no weight
// between f and h has to be guessed: large infeasible steps are taken while they pay.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace ocp {

class FilterLineSearch {
 public:
  enum class Verdict { kRejected, kFType, kHType };

  // Empties the filter; h_max = 1e4·max(1, h_0) bounds the violation any trial may have, and
  // h_min = 1e-4·max(1, h_0) is the violation below which f-type steps are allowed (Ipopt's rule).
  void Reset(double initial_violation) {
    entries_.clear();
    const double base = std::max(1.0, initial_violation);
    h_max_ = 1e4 * base;
    h_min_ = 1e-4 * base;
  }

  // Empties the filter at an iterate of violation h, keeping h_max and h_min (Ipopt fixes them
  // once); h_max grows only as far as 10 h where the iterate is already above it.
  void Restart(double violation) {
    entries_.clear();
    h_max_ = std::max(h_max_, 10.0 * violation);
  }

  // The verdict on a trial (f_trial, h_trial) at step α from (f, h), where slope = ∇f·d.
  Verdict Judge(double f, double h, double slope, double alpha, double f_trial, double h_trial) const {
    if (!std::isfinite(f_trial) || !std::isfinite(h_trial) || h_trial > h_max_) return Verdict::kRejected;
    for (const auto& [fe, he] : entries_)
      if (h_trial >= (1.0 - kGammaH) * he && f_trial >= fe - kGammaF * he) return Verdict::kRejected;
    const bool switching = slope < 0.0 && alpha * std::pow(-slope, 2.3) > std::pow(h, 1.1);
    // The decrease tests on f allow 10 ε |f| of round-off, as Ipopt's Compare_le does: near a
    // solution the predicted decrease falls below the rounding error of f, and an exact
    // comparison then rejects every step (the SQP on alpha_pinene took steps of 1e-4 at the
    // optimum, its dual infeasibility stuck at 2).
    const double roundoff = 10.0 * std::numeric_limits<double>::epsilon() * std::abs(f);
    if (switching && h <= h_min_)
      return f_trial - (f + kEta * alpha * slope) <= roundoff ? Verdict::kFType : Verdict::kRejected;
    return h_trial <= (1.0 - kGammaH) * h || f_trial - (f - kGammaF * h) <= roundoff ? Verdict::kHType
                                                                                       : Verdict::kRejected;
  }

  // True if (f, h) is below h_max and not dominated by the filter (a restoration phase's exit test).
  bool Acceptable(double f, double h) const {
    if (!std::isfinite(f) || !std::isfinite(h) || h > h_max_) return false;
    for (const auto& [fe, he] : entries_)
      if (h >= (1.0 - kGammaH) * he && f >= fe - kGammaF * he) return false;
    return true;
  }

  // Room for this many entries (one per accepted h-type step at most), so that Add does not
  // allocate inside a solver's iterations.
  void Reserve(std::size_t entries) { entries_.reserve(entries); }

  // After an accepted h-type step from (f, h): that point, with its margins, joins the filter.
  void Add(double f, double h) { entries_.emplace_back(f - kGammaF * h, (1.0 - kGammaH) * h); }

 private:
  static constexpr double kGammaH = 1e-5, kGammaF = 1e-5, kEta = 1e-4;
  std::vector<std::pair<double, double>> entries_;
  double h_max_ = 1e4, h_min_ = 1e-4;
};

}  // namespace ocp
