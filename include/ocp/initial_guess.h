// The check every solver makes of a user's initial guess before it starts.
#pragma once

#include <string>

#include "ocp/problem.h"
#include "ocp/solve_report.h"

namespace ocp {

// Empty if U is a finite nu × T matrix and θ a finite np vector; otherwise the reason.
inline std::string InitialGuessError(const Problem& problem, const Matrix& controls, const Vector& theta) {
  if (controls.rows() != problem.nu() || controls.cols() != problem.horizon())
    return "initial guess: U is " + std::to_string(controls.rows()) + " x " + std::to_string(controls.cols()) +
           ", expected nu x T = " + std::to_string(problem.nu()) + " x " + std::to_string(problem.horizon());
  if (theta.size() != problem.np())
    return "initial guess: theta has size " + std::to_string(theta.size()) + ", expected np = " +
           std::to_string(problem.np());
  if (!controls.allFinite()) return "initial guess: U has non-finite entries";
  if (!theta.allFinite()) return "initial guess: theta has non-finite entries";
  return "";
}

// The "could not start" checks every Solve makes first: the options' IsValid(&why), then the
// guess. On failure fills report.status (invalid options / invalid problem) and report.reason.
template <class Options>
bool ValidateSolveInputs(const Options& options, const Problem& problem, const Matrix& controls, const Vector& theta,
                         SolveReport& report) {
  std::string why;
  if (!options.IsValid(&why)) {
    report.status = SolveStatus::kInvalidOptions;
    report.reason = why;
    return false;
  }
  why = InitialGuessError(problem, controls, theta);
  if (!why.empty()) {
    report.status = SolveStatus::kInvalidProblem;
    report.reason = why;
    return false;
  }
  return true;
}

}  // namespace ocp
