// The ocpbench binary as a user runs it: bad input gives exit 2 and a one-line message naming
// the culprit (a table of cases, to grow into the catalogue of the reliability issue), and
// SIGINT during a run keeps every finished row in complete tables.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli/results_csv.h"

namespace ocp::bench {
namespace {

std::string TempDir(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  const std::string path =
      std::string(dir ? dir : "/tmp") + "/ocpbench_process_test_" + std::to_string(::getpid()) + "_" + name;
  std::filesystem::create_directories(path);
  return path;
}

struct Outcome {
  int exit_code = -1;
  std::string output;  // stderr and stdout
};

Outcome RunCli(const std::string& arguments) {
  const std::string command = std::string(OCPBENCH_BINARY) + " " + arguments + " 2>&1";
  Outcome o;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return o;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) o.output.append(buffer, n);
  const int status = ::pclose(pipe);
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

struct BadInput {
  std::string arguments;
  int exit_code;
  std::string message;  // must appear in the output
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void WriteAll(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(CliProcess, BadInputExitsTwoNamingTheCulprit) {
  const std::string dir = TempDir("bad");
  const std::string out = " --out " + dir + "/x.csv -q";
  // A good table, and copies spoilt in one field each, for merge.
  ASSERT_EQ(RunCli("run --task lqr --solver ddp,ilqr --repeats 1 --no-warmup -q --out " + dir + "/good.csv").exit_code, 0);
  const std::string good = ReadAll(dir + "/good.csv");
  const size_t row = good.find('\n') + 1;
  std::string bad_cost = good, bad_horizon = good;
  {
    // cost is column 16, horizon column 5 (results_csv.h); rewrite them in the first row.
    auto field_span = [&](const std::string& text, int column) {
      size_t begin = row;
      for (int c = 1; c < column; ++c) begin = text.find(',', begin) + 1;
      return std::make_pair(begin, text.find_first_of(",\n", begin));
    };
    auto [cb, ce] = field_span(good, 16);
    bad_cost.replace(cb, ce - cb, "cheap");
    auto [hb, he] = field_span(good, 5);
    bad_horizon.replace(hb, he - hb, "1.5");
  }
  WriteAll(dir + "/bad_cost.csv", bad_cost);
  WriteAll(dir + "/bad_horizon.csv", bad_horizon);
  WriteAll(dir + "/bad_header.csv", "task,solver\nlqr,ddp\n");
  WriteAll(dir + "/short_row.csv", good.substr(0, good.find('\n') + 1) + "lqr,default,shooting\n");
  WriteAll(dir + "/empty.csv", "");
  // Shard faults: a header-only table, a partial one, one of an older schema, a shard set with
  // a member missing, and one whose other member is stale (another plan: 2 repeats, not 1).
  const std::string header = good.substr(0, good.find('\n') + 1);
  WriteAll(dir + "/header_only.csv", header);
  WriteAll(dir + "/partial.csv", good.substr(0, good.rfind('\n', good.size() - 2) + 1));
  {
    // Three older schemas: before the integration_error column, before the kkt_error column too,
    // and before the shard columns as well.
    auto column = [](const char* name) {
      return static_cast<int>(std::find(ResultColumns().begin(), ResultColumns().end(), name) - ResultColumns().begin());
    };
    const int kkt_column = column("kkt_error"), integration_column = column("integration_error");
    ASSERT_EQ(integration_column, kkt_column + 1);
    std::string old = "", before_kkt = "", before_integration = "";
    std::istringstream lines(good);
    for (std::string line; std::getline(lines, line);) {
      std::vector<std::string> fields;
      std::stringstream split(line);
      for (std::string field; std::getline(split, field, ',');) fields.push_back(field);
      if (!line.empty() && line.back() == ',') fields.emplace_back();
      auto join = [&] {
        std::string joined;
        for (size_t j = 0; j < fields.size(); ++j) joined += (j ? "," : "") + fields[j];
        return joined;
      };
      fields.erase(fields.begin() + integration_column);
      before_integration += join() + "\n";
      fields.erase(fields.begin() + kkt_column);
      std::string joined = join();
      before_kkt += joined + "\n";
      for (int k = 0; k < 3; ++k) joined = joined.substr(0, joined.rfind(','));
      old += joined + "\n";
    }
    WriteAll(dir + "/old_schema.csv", old);
    WriteAll(dir + "/before_kkt.csv", before_kkt);
    WriteAll(dir + "/before_integration.csv", before_integration);
  }
  const std::string shard_run = "run --task lqr --solver ddp,ilqr --no-warmup -q --out " + dir + "/sh.csv";
  ASSERT_EQ(RunCli(shard_run + " --repeats 1 --shard 0/2").exit_code, 0);
  ASSERT_EQ(RunCli(shard_run + " --repeats 2 --shard 1/2").exit_code, 0);
  // Plans broken in one way each.
  const std::string runs = "runs:\n  - task: lqr\n    solvers: [ddp]\n";
  const std::vector<std::pair<std::string, std::string>> plans = {
      {"unknown_key", "output: x.csv\nrepeat: 3\n" + runs},
      {"bad_repeats", "output: x.csv\nrepeats: many\n" + runs},
      {"bad_warmup", "output: x.csv\nwarmup: maybe\n" + runs},
      {"no_runs", "output: x.csv\nname: empty\n"},
      {"no_solvers", "output: x.csv\nruns:\n  - task: lqr\n"},
      {"unknown_task", "output: x.csv\nruns:\n  - task: segway\n    solvers: [ddp]\n"},
      {"unknown_solver", "output: x.csv\nruns:\n  - task: lqr\n    solvers: [newton]\n"},
      {"open_list", "output: x.csv\nruns:\n  - task: lqr\n    solvers: [ddp\n"},
      {"empty_item", "output: x.csv\nruns:\n  - task: lqr\n    solvers: [ddp, , ilqr]\n"},
      {"bad_horizon", "output: x.csv\nruns:\n  - task: lqr\n    horizons: [10, -4]\n    solvers: [ddp]\n"},
      {"huge_horizon", "output: x.csv\nruns:\n  - task: lqr\n    horizon: 5000000\n    solvers: [ddp]\n"},
      {"bad_setting", "output: x.csv\nruns:\n  - task: lqr\n    solvers: [ddp]\n    set: [ddp]\n"},
      {"bad_value", "output: x.csv\nruns:\n  - task: lqr\n    solvers: [ddp]\n    set: [ddp.armijo=7]\n"},
      {"other_solver", "output: x.csv\nruns:\n  - task: lqr\n    solvers: [ddp]\n    set: [sqp.tolerance=1]\n"},
      {"bad_integrator", "output: x.csv\nruns:\n  - task: lqr\n    solvers: [ddp]\n    integrator: rk5\n"},
      {"bad_init", "output: x.csv\nruns:\n  - task: lqr\n    solvers: [ddp]\n    init: sideways\n"},
      {"no_output", runs},
      {"unknown_run_key", "output: x.csv\nruns:\n  - task: lqr\n    solvers: [ddp]\n    colour: red\n"},
  };
  for (const auto& [name, text] : plans) WriteAll(dir + "/" + name + ".yaml", text);
  std::vector<BadInput> catalogue = {
      {"solve --task segway", 2, "unknown task 'segway'"},
      {"converge --task steering --solver ipopt --horizons 25,50,75", 2, "must grow by one constant factor"},
      {"converge --task steering --solver ipopt --horizons 50", 2, "at least 2 horizons"},
      {"converge --task steering --solver ipopt --horizons 50,25", 2, "must increase (50 then 25)"},
      {"converge --task steering --solver ipopt --horizons 0,10", 2, "0 is not a positive horizon"},
      {"converge --task steering --solver ipopt --horizons 10,2x", 2, "--horizons: '2x' is not"},
      {"converge --task segway --solver ipopt --horizons 10,20", 2, "unknown task 'segway'"},
      {"converge --task steering --solver newton --horizons 10,20", 2, "unknown solver 'newton'"},
      {"converge --task steering --solver ipopt --horizons 10,20 --set ddp.max_iterations=3", 2, "names solver ddp"},
      {"converge --task steering --solver ipopt", 2, "--horizons is required"},
      {"solve --task pendulum --solver newton", 2, "unknown solver 'newton'"},
      {"solve --task pendulum --solver ddp --set ddp.max_iterations=-5", 2, "max_iterations"},
      {"solve --task pendulum --solver ddp --set ddp.max_iterations=many", 2, "'many' is not an integer"},
      {"solve --task pendulum --solver ddp --set ddp.tolx=1", 2, "unknown option 'tolx'"},
      {"solve --task pendulum --solver ddp --set ddp.gradient_tolerance=inf", 2, "gradient_tolerance must be finite"},
      {"solve --task pendulum --solver sqp --set sqp.tolerance=inf", 2, "tolerance must be finite"},
      {"solve --task pendulum --solver sqp --set sqp.bound_push=0.7", 2, "bound_push"},
      {"solve --task pendulum --solver ipopt --set ipopt.linear_solver=bogus", 2, "linear_solver 'bogus'"},
      {"solve --task pendulum --solver ipopt --set ipopt.mu_strategy=fastest", 2, "mu_strategy"},
      {"solve --task pendulum_window --solver ceres --set ceres.jacobians=analytic", 2, "'analytic' is not model or numeric"},
      {"solve --task pendulum_window --solver ceres --set ceres.linear_solver=magic", 2, "linear_solver 'magic'"},
      {"solve --task pendulum_window --solver sqp --set sqp.acceptable_tolerance=1e-12", 2, "acceptable_tolerance"},
      {"solve --task alpha_pinene --horizon 5 --solver pddp", 2, "at least one stage per sample interval"},
      {"solve --task pendulum --solver ddp --set ipopt.tolerance=1", 2, "ipopt"},
      {"solve --task pendulum --solver ddp --set ddp.max_iterations", 2, "ddp.max_iterations"},
      {"run --task pendulum --solver ddp --set ddp.armijo=2" + out, 2, "armijo"},
      {"run --task pendulum --solver ddp --shard 3/2" + out, 2, "shard"},
      {"run --task pendulum --solver ddp --shard x" + out, 2, "--shard 'x'"},
      {"run --task pendulum --solver ddp --out " + dir + "/s.csv --history " + dir + "/s.csv -q", 2, "name the same file"},
      {"run --task pendulum --solver ddp --out " + dir + " -q", 2, "is a directory"},
      {"run --task pendulum --solver ddp --out " + dir + "/good.csv/folder/s.csv -q", 2, "cannot create the folder"},
      {"run --task pendulum --solver ddp --init sideways" + out, 2, "sideways"},
      {"plan " + dir + "/no_such_plan.yaml", 2, "no_such_plan.yaml"},
      {"merge " + dir + "/no_such.csv -o " + dir + "/m.csv", 2, "no_such.csv"},
      {"merge " + dir + "/good.csv " + dir + "/good.csv -o " + dir + "/m.csv", 2, "good.csv:2 and"},
      {"merge " + dir + "/bad_cost.csv -o " + dir + "/m.csv", 2, "bad_cost.csv:2: column 16 (cost): 'cheap' is not a number"},
      {"merge " + dir + "/bad_horizon.csv -o " + dir + "/m.csv", 2, "column 5 (horizon): '1.5' is not an integer"},
      {"run --task '' --solver ddp" + out, 2, "--task: empty item"},
      {"run --task , --solver ddp" + out, 2, "--task: empty item"},
      {"run --task pendulum, --solver ddp" + out, 2, "--task: empty item"},
      {"run --task pendulum --solver '' " + out, 2, "--solver: empty item"},
      {"run --task pendulum --solver ddp --horizon ,,," + out, 2, "--horizon: empty item"},
      {"run --task pendulum --solver ddp --horizon ten" + out, 2, "'ten' is not a non-negative integer"},
      {"run --task pendulum --solver ddp --horizon 2000000" + out, 2, "more than 1000000"},
      {"run --task pendulum --solver ddp --repeats 0" + out, 2, "--repeats"},
      {"solve --task pendulum --horizon 2000000000", 2, "--horizon"},
      {"solve --task pendulum --horizon -3", 2, "--horizon"},
      {"plan " + dir, 2, "is a directory"},
      {"frobnicate", 2, "unknown command 'frobnicate'"},
      {"check --task segway", 2, "unknown task 'segway'"},
      {"check --task pendulum --integrator rk5", 2, "rk5"},
      {"run --task pendulum --solver ddp --integrator rk5" + out, 2, "rk5"},
      {"run --task pendulum --solver ddp --set ddp.max_iterations" + out, 2, "not solver.option=value"},
      {"run --task pendulum --solver ddp --set sqp.tolerance=1" + out, 2, "which this run does not use"},
      {"run --task pendulum --solver ddp,newton" + out, 2, "unknown solver 'newton'"},
      {"run --task pendulum,segway --solver ddp" + out, 2, "unknown task 'segway'"},
      {"run --task pendulum --solver ddp --shard 0/0" + out, 2, "shard"},
      {"run --task pendulum --solver ddp --shard -1/2" + out, 2, "shard"},
      {"run --task pendulum --solver ddp", 2, "--out"},
      {"run --task pendulum --solver ddp --set ddp.threads=0" + out, 2, "threads"},
      {"run --task pendulum --solver pddp-al --set pddp-al.inner.max_iterations=-1" + out, 2, "max_iterations"},
      {"run --task pendulum --solver bilevel-lbfgs --set bilevel-lbfgs.gradient_tolerance=-1" + out, 2, "gradient_tolerance"},
      {"run --task pendulum --solver lbfgs --set lbfgs.max_evaluations=0" + out, 2, "max_evaluations"},
      {"run --task pendulum --solver sqp --set sqp.max_restarts=-1" + out, 2, "max_restarts"},
      {"run --task pendulum --solver sqp --set sqp.restoration_penalty=0" + out, 2, "restoration_penalty"},
      {"run --task goddard_rocket --solver pddp-al --set pddp-al.state_bound_funnel=-1" + out, 2, "state_bound_funnel"},
      {"run --task pendulum --solver ipopt --set ipopt.print_level=99" + out, 2, "print_level"},
      {"solve --task pendulum --solver ddp --set ddp.verbose=sometimes", 2, "'sometimes'"},
      {"solve --task pendulum --solver ddp --set ddp.armijo=1e999", 2, "armijo"},
      {"solve --task pendulum --solver ddp --set ddp.armijo=nan", 2, "armijo"},
      {"merge " + dir + "/bad_header.csv -o " + dir + "/m.csv", 2, "bad_header.csv:1: the header"},
      {"merge " + dir + "/short_row.csv -o " + dir + "/m.csv", 2, "short_row.csv:2:"},
      {"merge " + dir + "/empty.csv -o " + dir + "/m.csv", 2, "empty.csv:1"},
      {"merge -o " + dir + "/m.csv", 2, "inputs"},
      {"merge " + dir + "/header_only.csv -o " + dir + "/m.csv", 2, "header_only.csv: holds no rows"},
      {"merge " + dir + "/partial.csv -o " + dir + "/m.csv", 2, "is partial: 1 of its 2 rows"},
      {"merge " + dir + "/old_schema.csv -o " + dir + "/m.csv", 2, "no plan_hash, shard, shard_rows columns"},
      {"merge " + dir + "/before_kkt.csv -o " + dir + "/m.csv", 2, "no kkt_error column"},
      {"merge " + dir + "/before_integration.csv -o " + dir + "/m.csv", 2, "no integration_error column"},
      {"merge " + dir + "/sh.shard0of2.csv -o " + dir + "/m.csv", 2, "shard(s) 1 of 2 missing"},
      {"merge " + dir + "/sh.shard0of2.csv " + dir + "/sh.shard1of2.csv -o " + dir + "/m.csv", 2, "missing"},
      {"merge --plan " + dir + "/no_runs.yaml", 2, "--shards"},
      {"merge --plan " + dir + "/unknown_key.yaml --shards 2", 2, "unknown_key.yaml"},
      {"merge " + dir + "/good.csv --plan " + dir + "/no_runs.yaml --shards 2", 2, "not both"},
      {"merge " + dir + "/good.csv", 2, "--out is required"},
      {"run --task lqr --solver ddp --shard 1/3" + out, 2, "the plan has 1 case(s), so at most 1 shards"},
      {"run --task lqr --solver ddp --resume --out " + dir + "/good.csv -q", 2, "--resume: '" + dir + "/good.csv' holds rows of plan"},
  };
  for (const auto& [name, text] : plans) {
    // The plan's line where it applies, its file always.
    catalogue.push_back({"plan " + dir + "/" + name + ".yaml -q", 2, name + ".yaml"});
  }
  for (const BadInput& c : catalogue) {
    const Outcome o = RunCli(c.arguments);
    EXPECT_EQ(o.exit_code, c.exit_code) << c.arguments << "\n" << o.output;
    EXPECT_NE(o.output.find(c.message), std::string::npos) << c.arguments << "\n" << o.output;
    EXPECT_NE(o.output.find("ocpbench"), std::string::npos) << c.arguments << "\n" << o.output;
    EXPECT_LE(std::count(o.output.begin(), o.output.end(), '\n'), 1) << c.arguments << ": one line\n" << o.output;
    EXPECT_LE(o.output.size(), 1000u) << c.arguments << ": a short message\n" << o.output;
  }
  std::printf("%zu bad inputs, each exit 2 with the culprit named\n", catalogue.size());
  // merge --replace-duplicates keeps one row per case.
  ASSERT_EQ(RunCli("merge --replace-duplicates " + dir + "/good.csv " + dir + "/good.csv -o " + dir + "/m.csv").exit_code, 0);
  EXPECT_EQ(ReadResultCsv(dir + "/m.csv").size(), ReadResultCsv(dir + "/good.csv").size());
  std::filesystem::remove_all(dir);
}

// `solve --init continuation` reports the strategy: the levels' path in the (full) reason, the
// iterations summed. A bad strategy is named like run's.
TEST(CliProcess, SolveTakesTheInitialisationStrategy) {
  const Outcome continued = RunCli("solve --task cartpole_long --horizon 100 --solver ilqr --init continuation --full");
  EXPECT_EQ(continued.exit_code, 0) << continued.output;
  EXPECT_NE(continued.output.find("[continuation by extension T=50: converged in "), std::string::npos) << continued.output;
  EXPECT_NE(continued.output.find("T=100: converged in "), std::string::npos) << continued.output;
  const Outcome plain = RunCli("solve --task cartpole_long --horizon 100 --solver ilqr --full");
  EXPECT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_EQ(plain.output.find("[continuation"), std::string::npos) << plain.output;
  const Outcome bad = RunCli("solve --task lqr --solver ilqr --init sideways");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("unknown initialisation 'sideways'"), std::string::npos) << bad.output;
}

// `solve --full` says whether the answer is the continuous problem's: the pendulum with θ free is
// RK4's (ocp/integration_error.h), with θ held it is resolved; a discrete model says why not.
TEST(CliProcess, SolveFullReportsTheIntegrationError) {
  const Outcome free = RunCli("solve --task pendulum --solver pddp --full");
  EXPECT_EQ(free.exit_code, 0) << free.output;
  EXPECT_NE(free.output.find("integration error: "), std::string::npos) << free.output;
  EXPECT_NE(free.output.find("a discretisation artefact"), std::string::npos) << free.output;
  const Outcome held = RunCli("solve --task pendulum --solver ddp --full");
  EXPECT_EQ(held.exit_code, 0) << held.output;
  EXPECT_NE(held.output.find("integration error: "), std::string::npos) << held.output;
  EXPECT_EQ(held.output.find("artefact"), std::string::npos) << held.output;
  const Outcome discrete = RunCli("solve --task lqr --solver ddp --full");
  EXPECT_NE(discrete.output.find("integration error: not computed (stage 0"), std::string::npos) << discrete.output;
}

// Outputs that are not plain files. A link is followed and stays a link; a device is written in
// place (a rename would put a regular file where /dev/full was), and a write error there exits
// 2 naming the path; a result table must be a file (resume and merge read it back, summaries go
// next to it). Devices are reached through links in the test's folder, so that a regression
// replaces a link, not the machine's /dev/full.
TEST(CliProcess, LinksAndDevicesAsOutputs) {
  namespace fs = std::filesystem;
  if (!fs::is_character_file("/dev/full") || !fs::is_character_file("/dev/null")) GTEST_SKIP() << "no /dev/full";
  const std::string dir = TempDir("devices");
  fs::create_symlink("/dev/full", dir + "/full.csv");
  fs::create_symlink("/dev/null", dir + "/null.csv");
  const std::string run = "run --task lqr --solver ilqr --repeats 1 --no-warmup -q ";

  const Outcome table_on_device = RunCli(run + "--out " + dir + "/full.csv");
  EXPECT_EQ(table_on_device.exit_code, 2) << table_on_device.output;
  EXPECT_NE(table_on_device.output.find("full.csv' is not a regular file (it links to '/dev/full')"), std::string::npos)
      << table_on_device.output;

  const Outcome history_on_full_disk = RunCli(run + "--out " + dir + "/s.csv --history " + dir + "/full.csv");
  EXPECT_EQ(history_on_full_disk.exit_code, 2) << history_on_full_disk.output;
  EXPECT_NE(history_on_full_disk.output.find("error while writing '" + dir + "/full.csv'"), std::string::npos)
      << history_on_full_disk.output;

  const Outcome trajectories_discarded = RunCli(run + "--out " + dir + "/s.csv --trajectories " + dir + "/null.csv");
  EXPECT_EQ(trajectories_discarded.exit_code, 0) << trajectories_discarded.output;

  WriteAll(dir + "/real.csv", "old\n");
  fs::create_symlink(dir + "/real.csv", dir + "/link.csv");
  const Outcome through_link = RunCli(run + "--out " + dir + "/link.csv");
  EXPECT_EQ(through_link.exit_code, 0) << through_link.output;
  EXPECT_EQ(ReadResultCsv(dir + "/real.csv").size(), 1u);

  EXPECT_TRUE(fs::is_symlink(dir + "/full.csv"));
  EXPECT_TRUE(fs::is_symlink(dir + "/null.csv"));
  EXPECT_TRUE(fs::is_symlink(dir + "/link.csv"));
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".partial-"), std::string::npos) << entry.path();
  fs::remove_all(dir);
}

// SIGINT after the first finished case: exit 128 + 2, and the tables hold exactly the finished
// rows, complete (the history's last line too), with no temporary left behind; --resume then
// runs the rest and keeps them.
TEST(CliProcess, InterruptKeepsEveryFinishedRow) {
  const std::string dir = TempDir("signal");
  const std::string args = "run --task pendulum,cartpole,acrobot,quadrotor --solver ddp,ilqr,sqp-fixed-theta --repeats 2 "
                           "--no-warmup --out " + dir + "/s.csv --history " + dir + "/h.csv --trajectories " + dir +
                           "/t.csv";
  int err[2];
  ASSERT_EQ(::pipe(err), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::dup2(err[1], 2);
    ::close(err[0]);
    const std::string command = "exec " + std::string(OCPBENCH_BINARY) + " " + args;
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(err[1]);
  FILE* progress = ::fdopen(err[0], "r");
  std::string text;
  char line[1024];
  bool signalled = false;
  while (std::fgets(line, sizeof line, progress)) {
    text += line;
    if (!signalled && std::string(line).rfind("[2/", 0) == 0) {  // the first case is done
      ::kill(child, SIGINT);
      signalled = true;
    }
  }
  std::fclose(progress);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(signalled) << text;
  ASSERT_TRUE(WIFEXITED(status)) << text;
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT) << text;
  EXPECT_NE(text.find("interrupted by signal 2"), std::string::npos) << text;

  const auto rows = ReadResultCsv(dir + "/s.csv");
  EXPECT_GE(rows.size(), 2u);   // the first case's two repeats at least
  EXPECT_LT(rows.size(), 24u);  // not the whole run
  std::ifstream history(dir + "/h.csv");
  std::string all((std::istreambuf_iterator<char>(history)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(all.empty());
  EXPECT_EQ(all.back(), '\n');
  EXPECT_TRUE(std::filesystem::exists(dir + "/s_summary.csv"));
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".partial-"), std::string::npos) << entry.path();

  // --resume runs only what is missing: the finished rows stay as they were (their times too).
  const Outcome resumed = RunCli(args + " --resume -q");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  const auto all_rows = ReadResultCsv(dir + "/s.csv");
  EXPECT_EQ(all_rows.size(), 24u);
  std::set<std::string> times;
  for (const ResultRow& r : all_rows) times.insert(r.at("task") + r.at("solver") + r.at("repeat") + r.at("wall_ms"));
  for (const ResultRow& r : rows)
    EXPECT_TRUE(times.count(r.at("task") + r.at("solver") + r.at("repeat") + r.at("wall_ms"))) << r.at("task");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ocp::bench
