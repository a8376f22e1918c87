// The ocpbench binary as a user runs it: bad input gives exit 2 and a one-line message naming
// the culprit (a table of cases, to grow into the catalogue of the reliability issue), and
// SIGINT during a run keeps every finished row in complete tables.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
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
  const char* message;  // must appear in the output
};

TEST(CliProcess, BadInputExitsTwoNamingTheCulprit) {
  const std::string dir = TempDir("bad");
  const std::string out = " --out " + dir + "/x.csv -q";
  const std::vector<BadInput> catalogue = {
      {"solve --task segway", 2, "unknown task 'segway'"},
      {"solve --task pendulum --solver newton", 2, "unknown solver 'newton'"},
      {"solve --task pendulum --solver ddp --set ddp.max_iterations=-5", 2, "max_iterations"},
      {"solve --task pendulum --solver ddp --set ddp.max_iterations=many", 2, "'many' is not an integer"},
      {"solve --task pendulum --solver ddp --set ddp.tolx=1", 2, "unknown option 'tolx'"},
      {"solve --task pendulum --solver ddp --set ddp.gradient_tolerance=inf", 2, "gradient_tolerance must be finite"},
      {"solve --task pendulum --solver sqp --set sqp.tolerance=inf", 2, "tolerance must be finite"},
      {"solve --task pendulum --solver sqp --set sqp.bound_push=0.7", 2, "bound_push"},
      {"solve --task pendulum --solver ipopt --set ipopt.linear_solver=bogus", 2, "linear_solver 'bogus'"},
      {"solve --task pendulum --solver ipopt --set ipopt.mu_strategy=fastest", 2, "mu_strategy"},
      {"solve --task pendulum --solver ddp --set ipopt.tolerance=1", 2, "ipopt"},
      {"solve --task pendulum --solver ddp --set ddp.max_iterations", 2, "ddp.max_iterations"},
      {"run --task pendulum --solver ddp --set ddp.armijo=2" + out, 2, "armijo"},
      {"run --task pendulum --solver ddp --shard 3/2" + out, 2, "shard"},
      {"run --task pendulum --solver ddp --shard x" + out, 2, "--shard 'x'"},
      {"run --task pendulum --solver ddp --out " + dir + "/s.csv --history " + dir + "/s.csv -q", 2, "name the same file"},
      {"run --task pendulum --solver ddp --out " + dir + " -q", 2, "is a directory"},
      {"run --task pendulum --solver ddp --out " + dir + "/no/such/folder/s.csv -q", 2, "cannot write"},
      {"run --task pendulum --solver ddp --init sideways" + out, 2, "sideways"},
      {"plan " + dir + "/no_such_plan.yaml", 2, "no_such_plan.yaml"},
      {"merge " + dir + "/no_such.csv -o " + dir + "/m.csv", 2, "no_such.csv"},
  };
  for (const BadInput& c : catalogue) {
    const Outcome o = RunCli(c.arguments);
    EXPECT_EQ(o.exit_code, c.exit_code) << c.arguments << "\n" << o.output;
    EXPECT_NE(o.output.find(c.message), std::string::npos) << c.arguments << "\n" << o.output;
    EXPECT_NE(o.output.find("ocpbench"), std::string::npos) << c.arguments << "\n" << o.output;
  }
  std::filesystem::remove_all(dir);
}

// SIGINT after the first finished case: exit 128 + 2, and the tables hold exactly the finished
// rows, complete (the history's last line too), with no temporary left behind.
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
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ocp::bench
