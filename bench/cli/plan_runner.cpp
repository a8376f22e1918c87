#include "plan_runner.h"

#include <csignal>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <set>

#include "atomic_file.h"
#include "ocp/integrator.h"
#include "ocp/integration_error.h"
#include "ocp/kkt_residual.h"
#include "ocp/timing.h"
#include "problems/ant.h"
#include "problems/registry.h"
#include "solver_registry.h"

namespace ocp::bench {
namespace {

std::string VariantName(const SolverSettings& settings) {
  if (settings.empty()) return "default";
  std::string text;
  for (const auto& [key, value] : settings) text += (text.empty() ? "" : ";") + key + "=" + value;
  return text;
}

// Whether the solver optimises θ: free, fixed, or none (np = 0).
std::string ThetaMode(const std::string& solver, const Problem& p) {
  if (p.np() == 0) return "none";
  // Single shooting of a window drops the process noise: another problem, compared apart.
  if (solver == "ceres-single-shooting") return "free-no-process-noise";
  // ddp and ilqr, with their -ms and -al forms, hold θ; so do the -fixed-theta baselines.
  const bool fixed = solver.rfind("ddp", 0) == 0 || solver.rfind("ilqr", 0) == 0 ||
                     solver.find("-fixed-theta") != std::string::npos;
  return fixed ? "fixed" : "free";
}

// The same optimality check for every row (ocp/kkt_residual.h), also for failed ones: a failure
// at a KKT point shows. NaN (an empty field) where it does not apply: a window solved without
// process noise is another problem than the transcription's.
double KktError(const Problem& problem, const std::string& theta_mode, const SolveReport& report) {
  if (theta_mode == "free-no-process-noise") return std::numeric_limits<double>::quiet_NaN();
  KktResidualOptions options;
  options.theta_fixed = theta_mode == "fixed";
  const KktResidual k = ComputeKktResidual(TranscriptionForm(problem), report.states, report.controls, report.theta, options);
  return k.computed ? k.error : std::numeric_limits<double>::quiet_NaN();
}

double IntegrationErrorOf(const Problem& problem, const SolveReport& report) {
  const IntegrationError e = ComputeIntegrationError(problem, report.states, report.controls, report.theta);
  return e.computed ? e.error : std::numeric_limits<double>::quiet_NaN();
}

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.12g", v);
  return text;
}

std::string TrajectoryNumber(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

// The signal that asked a plan to stop (0: none); set by the handler, read between solves.
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void RequestStop(int signal) { g_stop_signal = signal; }

// SIGINT / SIGTERM ask the running plan to stop after the solve under way; SA_RESETHAND makes a
// second one act as usual. The previous handlers come back at the end of the run.
class StopOnSignal {
 public:
  StopOnSignal() {
    g_stop_signal = 0;
    struct sigaction action = {};
    action.sa_handler = RequestStop;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopOnSignal() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  int signal() const { return g_stop_signal; }

 private:
  struct sigaction old_int_ = {}, old_term_ = {};
};

}  // namespace

Shard ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  Shard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    size_t used = 0;
    s.index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("");
    s.count = std::stoi(text.substr(slash + 1), &used);
    if (used != text.size() - slash - 1) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw PlanError("--shard '" + text + "' is not K/N");
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count)
    throw PlanError("--shard " + text + " is out of range (need 0 <= K < N)");
  return s;
}

std::vector<Case> ExpandPlan(const BenchmarkPlan& plan) {
  std::vector<Case> cases;
  for (size_t r = 0; r < plan.runs.size(); ++r) {
    const PlanEntry& entry = plan.runs[r];
    const std::string where = (plan.source.empty() ? "" : plan.source + ":" + std::to_string(entry.line) + ": ") +
                              "run " + std::to_string(r + 1) + " (" + entry.task + "): ";
    Initialization init = Initialization::kTask;
    try {
      tasks::FindTask(entry.task);
      ParseIntegrator(entry.integrator);
      init = ParseInitialization(entry.init);
    } catch (const std::exception& e) {
      throw PlanError(where + e.what());
    }
    const std::set<std::string> solvers(entry.solvers.begin(), entry.solvers.end());
    for (const auto& [solver, setting] : entry.settings)
      if (!solvers.count(solver))
        throw PlanError(where + "setting '" + solver + "." + setting.first + "' names solver " + solver +
                        ", which this run does not use");
    for (int horizon : entry.horizons.empty() ? std::vector<int>{0} : entry.horizons) {
      for (const std::string& solver : entry.solvers) {
        Case c{entry.task, solver, entry.integrator, "", horizon, {}};
        for (const auto& [name, setting] : entry.settings)
          if (name == solver) c.settings[setting.first] = setting.second;
        try {
          ValidateSolverSettings(solver, c.settings);
        } catch (const std::exception& e) {
          throw PlanError(where + e.what());
        }
        c.init = init;
        c.variant = VariantName(c.settings);
        if (init != Initialization::kTask)  // the CSV records the strategy with the settings
          c.variant = (c.settings.empty() ? "" : c.variant + ";") + "init=" + InitializationName(init);
        cases.push_back(std::move(c));
      }
    }
  }
  // Details for each task's smallest horizon only (horizon 0, the default, counts as its own).
  std::map<std::string, int> smallest;
  for (const Case& c : cases) {
    const int T = c.horizon == 0 ? tasks::FindTask(c.task).make({}).horizon() : c.horizon;
    auto [it, inserted] = smallest.emplace(c.task, T);
    if (!inserted) it->second = std::min(it->second, T);
  }
  for (Case& c : cases) {
    const int T = c.horizon == 0 ? tasks::FindTask(c.task).make({}).horizon() : c.horizon;
    c.record_details = T == smallest[c.task];
  }
  return cases;
}

std::vector<Case> SelectShard(const std::vector<Case>& cases, const Shard& shard) {
  std::vector<Case> selected;
  for (size_t i = 0; i < cases.size(); ++i)
    if (static_cast<int>(i % shard.count) == shard.index) selected.push_back(cases[i]);
  return selected;
}

std::string PlanHash(const std::vector<Case>& all_cases, int repeats, bool warmup) {
  std::uint64_t hash = 14695981039346656037ull;  // FNV-1a offset basis
  auto mix = [&hash](const std::string& text) {
    for (const char c : text + '\x1f') {  // unit separator: "ab","c" and "a","bc" differ
      hash ^= static_cast<unsigned char>(c);
      hash *= 1099511628211ull;  // FNV prime
    }
  };
  mix("repeats=" + std::to_string(repeats) + (warmup ? ";warmup" : ""));
  for (const Case& c : all_cases)
    for (const std::string& field : {c.task, std::to_string(c.horizon), c.integrator, c.solver, c.variant}) mix(field);
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

ShardIdentity IdentityOf(const std::vector<Case>& all_cases, const BenchmarkPlan& plan, const Shard& shard) {
  return {PlanHash(all_cases, plan.repeats, plan.warmup), shard,
          static_cast<int>(SelectShard(all_cases, shard).size()) * plan.repeats};
}

RunOutput RunPlan(const BenchmarkPlan& plan, const std::vector<Case>& cases, bool quiet,
                  const ShardIdentity* given_identity) {
  if (plan.output.empty())
    throw PlanError((plan.source.empty() ? std::string("the plan") : plan.source) + " has no output file");
  const ShardIdentity identity = given_identity ? *given_identity : IdentityOf(cases, plan, Shard{});
  const std::string shard_name = std::to_string(identity.shard.index) + "/" + std::to_string(identity.shard.count);
  // Check every output first: an unwritable or doubly named path fails before hours of computing.
  CheckOutputPaths({plan.output, plan.history, plan.trajectories});
  std::unique_ptr<AtomicFile> history_file, trajectories_file;
  std::ostringstream unused;
  if (!plan.history.empty()) {
    history_file = std::make_unique<AtomicFile>(plan.history);
    history_file->stream() << "task,horizon,integrator,solver,variant,iteration,time_s,cost,infeasibility,stationarity,"
                              "step,regularization\n";
  }
  if (!plan.trajectories.empty()) {
    trajectories_file = std::make_unique<AtomicFile>(plan.trajectories);
    trajectories_file->stream() << "task,horizon,integrator,solver,variant,kind,stage,index,time,value,name\n";
  }
  std::ostream& history = history_file ? history_file->stream() : unused;
  std::ostream& trajectories = trajectories_file ? trajectories_file->stream() : unused;
  RunOutput output;
  // --resume: the finished rows of an earlier run, by case; their history and trajectories are
  // carried over (after the header) into the new files.
  std::set<std::string> done;
  auto case_key = [](const std::string& task, int horizon, const std::string& integrator, const std::string& solver,
                     const std::string& variant, int repeat) {
    return task + "|" + std::to_string(horizon) + "|" + integrator + "|" + solver + "|" + variant + "|" +
           std::to_string(repeat);
  };
  if (plan.resume && std::filesystem::exists(plan.output)) {
    for (ResultRow& r : ReadResultCsv(plan.output)) {
      if (r.at("plan_hash") != identity.plan_hash || r.at("shard") != shard_name)
        throw PlanError("--resume: '" + plan.output + "' holds rows of plan " + r.at("plan_hash") + " shard " +
                        r.at("shard") + ", this run is plan " + identity.plan_hash + " shard " + shard_name +
                        " (the plan or the sharding changed); remove it or run without --resume");
      done.insert(case_key(r.at("task"), std::stoi(r.at("horizon")), r.at("integrator"), r.at("solver"),
                           r.at("variant"), std::stoi(r.at("repeat"))));
      if (!(r.at("status") == "converged" || r.at("status") == "max_iterations")) ++output.unusable;
      output.rows.push_back(std::move(r));
    }
    auto carry = [](const std::string& path, std::ostream& into) {
      std::ifstream old(path);
      std::string line;
      if (!std::getline(old, line)) return;  // the header is written already
      while (std::getline(old, line)) into << line << "\n";
    };
    if (history_file && std::filesystem::exists(plan.history)) carry(plan.history, history);
    if (trajectories_file && std::filesystem::exists(plan.trajectories)) carry(plan.trajectories, trajectories);
    if (!quiet) std::fprintf(stderr, "resume: %zu rows of %s kept\n", output.rows.size(), plan.output.c_str());
  }
  const StopOnSignal stop;
  const Clock::time_point start = Clock::now();
  const int total = static_cast<int>(cases.size());
  output.cases_total = total;
  for (int k = 0; k < total && !stop.signal(); ++k) {
    const Case& c = cases[k];
    const tasks::TaskOptions task_options{c.horizon, ParseIntegrator(c.integrator)};
    const Problem problem = tasks::FindTask(c.task).make(task_options);
    auto solve = [&] { return SolveWithInitialization(c.task, task_options, problem, c.solver, c.settings, c.init); };
    RunContext context{c.task,         c.variant,         FindSolver(c.solver).form,
                       c.solver,       c.integrator,      ThetaMode(c.solver, problem),
                       problem.horizon(), problem.nx(),   problem.nu(),
                       problem.np(),   0,
                       identity.plan_hash, shard_name, identity.rows};
    int finished = 0, missing = 0;
    for (int repeat = 0; repeat < plan.repeats; ++repeat)
      if (!done.count(case_key(c.task, problem.horizon(), c.integrator, c.solver, c.variant, repeat))) ++missing;
    if (missing > 0 && plan.warmup) solve();
    for (int repeat = 0; repeat < plan.repeats && !stop.signal(); ++repeat, ++finished) {
      if (done.count(case_key(c.task, problem.horizon(), c.integrator, c.solver, c.variant, repeat))) continue;
      tasks::TakeMujocoWarnings();  // not the warm-up's
      const SolveReport report = solve();
      // A simulator that complained during the solve says so (the table has no reason column).
      if (const std::string warnings = tasks::TakeMujocoWarnings(); !warnings.empty()) {
        std::fprintf(stderr, "%s T=%d %s repeat %d: %s\n", c.task.c_str(), problem.horizon(), c.solver.c_str(),
                     repeat + 1, warnings.c_str());
      }
      context.repeat = repeat;
      output.rows.push_back(MakeResultRow(context, report, KktError(problem, context.theta_mode, report),
                                                IntegrationErrorOf(problem, report)));
      if (!report.usable()) ++output.unusable;
      const std::string prefix = c.task + "," + std::to_string(problem.horizon()) + "," + c.integrator + "," +
                                 c.solver + "," + (c.variant.find(',') == std::string::npos ? c.variant : "\"" + c.variant + "\"") + ",";
      const int n_history = static_cast<int>(report.history.size());
      const int stride = std::max(1, (n_history + kMaxHistoryRows - 1) / kMaxHistoryRows);
      if (repeat == 0 && c.record_details && history_file)
        for (int i = 0; i < n_history; ++i) {
          if (i % stride != 0 && i != n_history - 1) continue;
          const IterationRecord& h = report.history[i];
          history << prefix << h.iteration << "," << Number(h.time_s) << "," << Number(h.cost) << ","
                  << Number(h.infeasibility) << "," << Number(h.stationarity) << "," << Number(h.step) << ","
                  << Number(h.regularization) << "\n";
        }
      if (repeat == 0 && c.record_details && trajectories_file && report.states.cols() == problem.horizon() + 1) {
        // Ten digits and each series' name on its stage-0 row only: the default plan's file stays
        // near 4 MB (twelve digits and a name on every row made it 5.1 MB), and plots need no more.
        for (int t = 0; t <= problem.horizon(); ++t)
          for (int i = 0; i < problem.nx(); ++i)
            trajectories << prefix << "x," << t << "," << i << "," << TrajectoryNumber(problem.time(t)) << ","
                         << TrajectoryNumber(report.states(i, t)) << "," << (t == 0 ? problem.state_name(i) : "")
                         << "\n";
        for (int t = 0; t < report.controls.cols(); ++t)
          for (int i = 0; i < problem.nu(); ++i)
            trajectories << prefix << "u," << t << "," << i << "," << TrajectoryNumber(problem.time(t)) << ","
                         << TrajectoryNumber(report.controls(i, t)) << "," << (t == 0 ? problem.control_name(i) : "")
                         << "\n";
      }
      if (!quiet) {
        const double elapsed = SecondsSince(start);
        const double eta = elapsed / (k + (repeat + 1.0) / plan.repeats) * total - elapsed;
        std::fprintf(stderr, "[%d/%d] %s T=%d %s%s repeat %d/%d: %s, %d it, %.3g ms (elapsed %.1f s, ETA %.0f s)\n",
                     k + 1, total, c.task.c_str(), problem.horizon(), c.solver.c_str(),
                     c.variant == "default" ? "" : (" [" + c.variant + "]").c_str(), repeat + 1, plan.repeats,
                     SolveStatusName(report.status).c_str(), report.iterations, 1e3 * report.timing.total_s, elapsed,
                     eta);
      }
    }
    if (finished == plan.repeats) ++output.cases_run;
  }
  output.interrupting_signal = stop.signal();
  FinalizeRows(output.rows);
  WriteResultCsv(plan.output, output.rows);
  if (history_file) history_file->Commit();
  if (trajectories_file) trajectories_file->Commit();
  return output;
}

}  // namespace ocp::bench
