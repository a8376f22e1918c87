#include "cli/convergence_study.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "cli/benchmark_plan.h"

namespace ocp::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Number(double v, const char* format = "%.10g") {
  if (std::isnan(v)) return "";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

// Quoted when it holds a comma or a quote (RFC 4180).
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace

std::vector<ConvergenceRow> ConvergenceColumns(const std::vector<int>& horizons, const std::vector<double>& costs,
                                               double reference) {
  if (horizons.size() != costs.size()) throw PlanError("convergence: one cost per horizon");
  if (horizons.size() < 2) throw PlanError("--horizons: a convergence study needs at least 2 horizons (3 for an order)");
  for (size_t k = 0; k < horizons.size(); ++k) {
    if (horizons[k] < 1) throw PlanError("--horizons: " + std::to_string(horizons[k]) + " is not a positive horizon");
    if (k > 0 && horizons[k] <= horizons[k - 1])
      throw PlanError("--horizons: must increase (" + std::to_string(horizons[k - 1]) + " then " +
                      std::to_string(horizons[k]) + ")");
  }
  const double ratio = static_cast<double>(horizons[1]) / horizons[0];
  for (size_t k = 2; k < horizons.size(); ++k) {
    // T_k / T_{k-1} = T_1 / T_0 exactly, in integers (e.g. 25, 50, 100 or 40, 60, 90).
    if (static_cast<long long>(horizons[k]) * horizons[0] != static_cast<long long>(horizons[k - 1]) * horizons[1]) {
      throw PlanError("--horizons: must grow by one constant factor for an observed order (" +
                      std::to_string(horizons[0]) + " -> " + std::to_string(horizons[1]) + " but " +
                      std::to_string(horizons[k - 1]) + " -> " + std::to_string(horizons[k]) + ")");
    }
  }
  std::vector<ConvergenceRow> rows(horizons.size());
  for (size_t k = 0; k < horizons.size(); ++k) {
    ConvergenceRow& row = rows[k];
    row.horizon = horizons[k];
    row.cost = costs[k];
    row.difference = k > 0 ? costs[k] - costs[k - 1] : kNaN;
    row.observed_order = row.extrapolated = row.estimated_error = kNaN;
    row.reference_error = costs[k] - reference;  // NaN without a reference
    if (k < 2) continue;
    const double previous = rows[k - 1].difference, current = row.difference;
    if (!std::isfinite(previous) || !std::isfinite(current)) {
      row.note = "a cost is not finite";
    } else if (current == 0.0 || previous == 0.0) {
      row.note = "no change between grids (exact, or at round-off)";
    } else if ((current > 0.0) != (previous > 0.0)) {
      row.note = "differences change sign: not in the asymptotic range";
    } else {
      const double order = std::log(previous / current) / std::log(ratio);
      if (order > 0.0) {
        const double growth = std::pow(ratio, order);
        row.observed_order = order;
        row.estimated_error = std::abs(current / (growth - 1.0));
        row.extrapolated = row.cost + current / (growth - 1.0);
      } else {
        row.note = "differences do not shrink";
      }
    }
  }
  return rows;
}

ConvergenceStudy StudyConvergence(const std::function<Problem(int horizon)>& make, const tasks::TaskReference& reference,
                                  const std::string& solver, const std::vector<int>& horizons,
                                  const SolverSettings& settings) {
  ValidateSolverSettings(solver, settings);
  ConvergenceColumns(horizons, std::vector<double>(horizons.size(), 0.0));  // validates before solving
  ConvergenceStudy study;
  study.solver = solver;
  study.reference = reference;
  std::vector<double> costs;
  std::vector<SolveReport> reports;
  for (int horizon : horizons) {
    const Problem problem = make(horizon);
    if (study.task.empty()) study.task = problem.name();
    std::fprintf(stderr, "converge: %s with %s at T = %d\n", study.task.c_str(), solver.c_str(), horizon);
    reports.push_back(RunSolver(solver, problem, settings));
    costs.push_back(reports.back().cost);
  }
  study.rows = ConvergenceColumns(horizons, costs, reference.cost);
  for (size_t k = 0; k < reports.size(); ++k) {
    ConvergenceRow& row = study.rows[k];
    row.status = reports[k].status;
    row.iterations = reports[k].iterations;
    if (row.status != SolveStatus::kConverged) {
      row.note = SolveStatusName(row.status) + (row.note.empty() ? "" : "; " + row.note);
    }
  }
  return study;
}

ConvergenceStudy StudyConvergence(const std::string& task, const std::string& solver, const std::vector<int>& horizons,
                                  const SolverSettings& settings, Integrator integrator) {
  const tasks::TaskInfo& info = tasks::FindTask(task);
  ConvergenceStudy study = StudyConvergence([&](int T) { return info.make({T, integrator}); }, info.reference,
                                            solver, horizons, settings);
  study.task = task;
  study.integrator = integrator;
  return study;
}

std::string ConvergenceStudy::Text() const {
  std::string text = task + " with " + solver + " (" + IntegratorName(integrator) + ")";
  text += reference.known() ? ", reference " + Number(reference.cost) + " (" + reference.source + ")\n"
                            : ", no published reference\n";
  char line[512];
  std::snprintf(line, sizeof line, "%8s  %-16s %6s  %-18s %-11s %-7s %-18s %-11s %-11s %s\n", "T", "status", "iter",
                "cost", "difference", "order", "extrapolated", "est. error", "ref. error", "note");
  text += line;
  for (const ConvergenceRow& r : rows) {
    std::snprintf(line, sizeof line, "%8d  %-16s %6d  %-18s %-11s %-7s %-18s %-11s %-11s %s\n", r.horizon,
                  SolveStatusName(r.status).c_str(), r.iterations, Number(r.cost, "%.12g").c_str(),
                  Number(r.difference, "%.3e").c_str(), Number(r.observed_order, "%.3f").c_str(),
                  Number(r.extrapolated, "%.12g").c_str(), Number(r.estimated_error, "%.3e").c_str(),
                  Number(r.reference_error, "%.3e").c_str(), r.note.c_str());
    text += line;
  }
  return text;
}

std::string ConvergenceStudy::Csv() const {
  std::string csv =
      "task,solver,integrator,horizon,status,iterations,cost,difference,observed_order,extrapolated,"
      "estimated_error,reference,reference_error,note\n";
  for (const ConvergenceRow& r : rows) {
    csv += task + "," + solver + "," + IntegratorName(integrator) + "," + std::to_string(r.horizon) + "," +
           SolveStatusName(r.status) + "," + std::to_string(r.iterations) + "," + Number(r.cost, "%.17g") + "," +
           Number(r.difference, "%.17g") + "," + Number(r.observed_order, "%.6g") + "," +
           Number(r.extrapolated, "%.17g") + "," + Number(r.estimated_error, "%.17g") + "," +
           Number(reference.cost, "%.17g") + "," +
           Number(r.reference_error, "%.17g") + "," + CsvField(r.note) + "\n";
  }
  return csv;
}

}  // namespace ocp::bench
