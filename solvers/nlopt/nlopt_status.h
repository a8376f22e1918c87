// NLopt's result codes and exceptions, in words and as SolveStatus, shared by the NLopt solvers.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlopt.hpp>

#include "ocp/solve_report.h"

namespace ocp::nlopt_support {

// "FTOL_REACHED: relative change of the objective below ftol_rel", ...
std::string ResultName(nlopt::result result);

// How an NLopt run ended: its code (if it returned) or the exception it threw, translated.
struct Outcome {
  bool returned = false;            // false: NLopt threw
  nlopt::result result = nlopt::FAILURE;
  SolveStatus error_status = SolveStatus::kNotRun;  // for a throw: the status it maps to
  bool roundoff_limited = false;    // the throw was nlopt::roundoff_limited (a stop, not an error)
  // NLopt ended at an iterate worth judging: it returned, or threw round-off or its generic
  // failure (L-BFGS's line search ends that way near an optimum); not a forced stop, invalid
  // arguments or exhausted memory.
  bool at_iterate = false;
  std::string message;              // code name, or the exception's kind and what()
};

// Runs `body` (NLopt set-up and optimize(), which returns the result) and catches what NLopt
// throws there: nlopt::roundoff_limited (numerical failure), nlopt::forced_stop (the solver's own
// stop request, whose reason the caller holds), std::invalid_argument (invalid options or bounds),
// std::bad_alloc and std::runtime_error (failure).
Outcome Guarded(const std::function<nlopt::result()>& body);

// One NLopt minimisation: the algorithm on box bounds with the relative tolerances and the
// evaluation budget (vector_storage > 0 sets L-BFGS's memory). `objective(x, grad)` returns f
// and fills grad if non-null; it may throw nlopt::forced_stop to end the run. z is the start and
// receives NLopt's best point. Runs Guarded, so NLopt's exceptions become the Outcome.
struct MinimizeSettings {
  nlopt::algorithm algorithm;
  std::vector<double> lower, upper;
  double relative_cost_tolerance = 0.0, relative_step_tolerance = 0.0;
  int max_evaluations = 0;
  int vector_storage = 0;
};
Outcome Minimize(const MinimizeSettings& settings, const std::function<double(const double*, double*)>& objective,
                 std::vector<double>& z);

// The threshold on the projected gradient's ∞-norm g: tolerance · max(1, |J|), and also
// √tolerance · max(1, |J|) / (√n · max(1, ‖z‖₂)), i.e. the linear model's change over a step of
// the iterate's own size (≤ √n · g · ‖z‖₂) is a small part of J. The first alone lets a far
// iterate pass (from z = 1e150, J = 1e301 with a gradient of 1e152); far from the optimum of a
// convex J, gᵀ(z - z*) ≥ J - J* keeps the second from passing, while at an optimum it is far
// looser than the first.
double GradientThreshold(double tolerance, double cost, const Eigen::VectorXd& z);

// Sets report.status and report.reason from how NLopt ended and the final first-order test
// (stationarity ≤ threshold): converged if the test passes and NLopt returned or stopped on
// round-off (NLopt's own reason is kept in the text); NLopt's failures (exceptions, forced
// stops) are never converted into convergence: they keep their status, MAXEVAL → max
// iterations, and any other stop (ftol, xtol, ...) → numerical failure, naming both.
void SetStatus(const Outcome& outcome, double stationarity, double threshold, SolveReport& report);

}  // namespace ocp::nlopt_support
