// NLopt's result codes and exceptions, in words and as SolveStatus, shared by the NLopt solvers.
#pragma once

#include <functional>
#include <string>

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
  std::string message;              // code name, or the exception's kind and what()
};

// Runs `body` (NLopt set-up and optimize(), which returns the result) and catches what NLopt
// throws there: nlopt::roundoff_limited (numerical failure), nlopt::forced_stop (the solver's own
// stop request, whose reason the caller holds), std::invalid_argument (invalid options or bounds),
// std::bad_alloc and std::runtime_error (failure).
Outcome Guarded(const std::function<nlopt::result()>& body);

// Sets report.status and report.reason from how NLopt ended and the final first-order test
// (stationarity ≤ threshold): converged if the test passes (NLopt's own reason is kept in the
// text, and a round-off stop is fine); else NLopt's exception status, MAXEVAL → max iterations,
// and any other stop (ftol, xtol, ...) → numerical failure, naming both.
void SetStatus(const Outcome& outcome, double stationarity, double threshold, SolveReport& report);

}  // namespace ocp::nlopt_support
