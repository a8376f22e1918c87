#include "nlopt_status.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <new>
#include <stdexcept>

namespace ocp::nlopt_support {

std::string ResultName(nlopt::result result) {
  switch (result) {
    case nlopt::SUCCESS: return "SUCCESS";
    case nlopt::STOPVAL_REACHED: return "STOPVAL_REACHED: objective below stopval";
    case nlopt::FTOL_REACHED: return "FTOL_REACHED: objective change below ftol_rel";
    case nlopt::XTOL_REACHED: return "XTOL_REACHED: step below xtol_rel";
    case nlopt::MAXEVAL_REACHED: return "MAXEVAL_REACHED: max_evaluations used";
    case nlopt::MAXTIME_REACHED: return "MAXTIME_REACHED";
    case nlopt::FAILURE: return "FAILURE";
    case nlopt::INVALID_ARGS: return "INVALID_ARGS";
    case nlopt::OUT_OF_MEMORY: return "OUT_OF_MEMORY";
    case nlopt::ROUNDOFF_LIMITED: return "ROUNDOFF_LIMITED";
    case nlopt::FORCED_STOP: return "FORCED_STOP";
    default: return "result code " + std::to_string(static_cast<int>(result));
  }
}

Outcome Guarded(const std::function<nlopt::result()>& body) {
  Outcome outcome;
  try {
    outcome.result = body();
    outcome.returned = true;
    outcome.at_iterate = true;
    outcome.message = "NLopt: " + ResultName(outcome.result);
  } catch (const nlopt::roundoff_limited&) {
    outcome.error_status = SolveStatus::kNumericalFailure;
    outcome.roundoff_limited = true;
    outcome.at_iterate = true;
    outcome.message = "NLopt: roundoff-limited (no further progress possible in floating point)";
  } catch (const nlopt::forced_stop&) {
    outcome.error_status = SolveStatus::kNumericalFailure;
    outcome.message = "NLopt: forced stop";
  } catch (const std::invalid_argument& e) {
    outcome.error_status = SolveStatus::kInvalidOptions;
    outcome.message = std::string("NLopt: invalid arguments (") + e.what() + ")";
  } catch (const std::bad_alloc&) {
    outcome.error_status = SolveStatus::kNumericalFailure;
    outcome.message = "NLopt: out of memory";
  } catch (const std::runtime_error& e) {
    outcome.error_status = SolveStatus::kNumericalFailure;
    outcome.at_iterate = true;
    outcome.message = std::string("NLopt: failure (") + e.what() + ")";
  }
  return outcome;
}

Outcome Minimize(const MinimizeSettings& s, const std::function<double(const double*, double*)>& objective,
                 std::vector<double>& z) {
  using Objective = std::function<double(const double*, double*)>;
  auto trampoline = [](unsigned, const double* x, double* grad, void* data) {
    return (*static_cast<const Objective*>(data))(x, grad);
  };
  double f = NAN;
  return Guarded([&] {
    nlopt::opt opt(s.algorithm, static_cast<unsigned>(z.size()));
    opt.set_lower_bounds(s.lower);
    opt.set_upper_bounds(s.upper);
    opt.set_min_objective(trampoline, const_cast<Objective*>(&objective));
    opt.set_ftol_rel(s.relative_cost_tolerance);
    opt.set_xtol_rel(s.relative_step_tolerance);
    opt.set_maxeval(s.max_evaluations);
    if (s.vector_storage > 0) opt.set_vector_storage(s.vector_storage);
    return opt.optimize(z, f);
  });
}

double GradientThreshold(double tolerance, double cost, const Eigen::VectorXd& z) {
  const double scale = std::max(1.0, std::abs(cost));
  const double n = std::max<double>(1.0, static_cast<double>(z.size()));
  return std::min(tolerance * scale, std::sqrt(tolerance) * scale / (std::sqrt(n) * std::max(1.0, z.norm())));
}

void SetStatus(const Outcome& outcome, double stationarity, double threshold, SolveReport& report) {
  char gradient_text[96];
  std::snprintf(gradient_text, sizeof gradient_text, "projected gradient %.3g %s %.3g", stationarity,
                stationarity <= threshold ? "<=" : ">", threshold);
  if (stationarity <= threshold && (outcome.returned || outcome.roundoff_limited)) {
    report.status = SolveStatus::kConverged;
    report.reason = std::string(gradient_text) + " (" + outcome.message + ")";
  } else if (!outcome.returned) {
    report.status = outcome.error_status;
    report.reason = outcome.message + "; " + gradient_text;
  } else if (outcome.result == nlopt::MAXEVAL_REACHED) {
    report.status = SolveStatus::kMaxIterations;
    report.reason = outcome.message + "; " + gradient_text;
  } else {
    report.status = SolveStatus::kNumericalFailure;
    report.reason = "stopped (" + outcome.message + ") before the gradient test: " + gradient_text;
  }
}

}  // namespace ocp::nlopt_support
