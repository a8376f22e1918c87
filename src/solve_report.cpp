#include "ocp/solve_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace ocp {

std::string SolveStatusName(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged: return "converged";
    case SolveStatus::kMaxIterations: return "max_iterations";
    case SolveStatus::kDiverged: return "diverged";
    case SolveStatus::kNumericalFailure: return "numerical_failure";
    case SolveStatus::kInvalidOptions: return "invalid_options";
    case SolveStatus::kInvalidProblem: return "invalid_problem";
    case SolveStatus::kNotRun: return "not_run";
  }
  return "unknown";
}

namespace {
template <class M>
bool AllFinite(const M& m) { return m.size() == 0 || m.allFinite(); }
}  // namespace

std::string IterationLimitProgress(const SolveReport& report) {
  const std::vector<IterationRecord>& h = report.history;
  if (h.size() < 2) return "";
  const size_t span = std::min(h.size() - 1, std::max<size_t>(5, (h.size() - 1) / 10));
  const IterationRecord& from = h[h.size() - 1 - span];
  const IterationRecord& to = h.back();
  if (!std::isfinite(from.cost) || !std::isfinite(to.cost)) return "";
  const double change = (to.cost - from.cost) / std::max(1.0, std::abs(from.cost));
  char line[200];
  std::snprintf(line, sizeof line, "; over its last %d iterations the cost went %.8g -> %.8g (%+.2g relative)",
                to.iteration - from.iteration, from.cost, to.cost, change);
  return line;
}

void ApplyStatusRule(SolveReport* report) {
  if (report->status == SolveStatus::kMaxIterations && report->reason.find(kIterationLimitProgressMark) == std::string::npos) {
    report->reason += IterationLimitProgress(*report);
  }
  if (!report->usable()) return;
  std::string broken;
  SolveStatus status = SolveStatus::kDiverged;
  if (!std::isfinite(report->cost)) {
    broken = "the cost is not finite";
  } else if (!AllFinite(report->states) || !AllFinite(report->controls) || !AllFinite(report->theta)) {
    broken = "the iterate (states, controls or theta) is not finite";
  } else if (report->status == SolveStatus::kConverged) {
    status = SolveStatus::kNumericalFailure;
    if (!std::isfinite(report->stationarity)) {
      broken = "the stationarity measure is not finite";
    } else if (!std::isfinite(report->max_defect) || !std::isfinite(report->max_bound_violation)) {
      broken = "the defect or bound violation is not finite";
    }
  }
  if (broken.empty()) return;
  report->reason = "not " + SolveStatusName(report->status) + ": " + broken + " (solver: " + report->reason + ")";
  report->status = status;
}

std::string SolveReport::BriefReport() const {
  char line[256];
  std::snprintf(line, sizeof line, "%s: %s after %d iterations, cost %.10g, stationarity %.3g, %.2f ms",
                solver.c_str(), SolveStatusName(status).c_str(), iterations, cost, stationarity,
                1e3 * timing.total_s);
  return line;
}

std::string SolveReport::FullReport() const {
  std::string out = BriefReport() + "\n  reason: " + reason + "\n";
  char line[256];
  std::snprintf(line, sizeof line,
                "  initial cost %.10g, max bound violation %.3g, derivatives: %s\n"
                "  time [ms]: derivatives %.2f, backward %.2f, forward %.2f, total %.2f\n",
                initial_cost, max_bound_violation, derivative_source.c_str(), 1e3 * timing.derivatives_s,
                1e3 * timing.backward_s, 1e3 * timing.forward_s, 1e3 * timing.total_s);
  out += line;
  out += "  iter      time[ms]            cost  stationarity      step       reg\n";
  for (const IterationRecord& r : history) {
    std::snprintf(line, sizeof line, "  %4d  %12.3f  %14.8e  %12.3e  %8.4f  %8.1e\n", r.iteration, 1e3 * r.time_s,
                  r.cost, r.stationarity, r.step, r.regularization);
    out += line;
  }
  return out;
}

}  // namespace ocp
