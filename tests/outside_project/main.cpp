// A task defined outside ocpbench: a damped mass-spring with the stiffness as θ, discretised
// by RK4 with the public headers. Exits non-zero if anything is off.
#include <cmath>
#include <cstdio>

#include <ocp/autodiff.h>
#include <ocp/derivative_check.h>
#include <ocp/problem.h>
#include <ocp/solvers/ipopt_solver.h>
#include <ocp/solvers/pddp_solver.h>
#include <ocp/tasks/registry.h>
#include <ocp/warm_start.h>

struct MassSpring {
  static constexpr int kNx = 2, kNu = 1, kNp = 1;
  template <class T>
  void operator()(const T* x, const T* u, const T* p, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = -p[0] * x[0] - 0.1 * x[1] + u[0];
  }
};
struct Effort {
  static constexpr int kNx = 2, kNu = 1, kNp = 1;
  template <class T>
  T operator()(const T* x, const T* u, const T*) const { return 0.5 * (x[0] * x[0] + u[0] * u[0]); }
};
struct Final {
  static constexpr int kNx = 2, kNp = 1;
  template <class T>
  T operator()(const T* x, const T*) const { return 10.0 * (x[0] * x[0] + x[1] * x[1]); }
};

int main() {
  ocp::ProblemDefinition def;
  def.name = "mass_spring";
  auto dynamics = ocp::MakeDiscretizedDynamics(MassSpring{}, ocp::Integrator::kRK4, 0.05);
  auto cost = ocp::MakeAutoDiffStageCost(Effort{});
  def.stages.assign(20, ocp::Stage{dynamics, cost});
  def.terminal_cost = ocp::MakeAutoDiffTerminalCost(Final{});
  def.x0 = ocp::Vector::Ones(2);
  def.theta = ocp::Vector::Constant(1, 4.0);
  def.theta_bounds = ocp::Bounds::Box(ocp::Vector::Constant(1, 1.0), ocp::Vector::Constant(1, 10.0));
  const ocp::Problem problem(def);

  const ocp::Vector x = ocp::Vector::Ones(2), u = ocp::Vector::Constant(1, 0.3), lambda = ocp::Vector::Ones(2);
  const auto check = ocp::CheckDynamicsDerivatives(problem.dynamics(0), x, u, problem.nominal_theta(), lambda);
  std::printf("outside task %s: T=%d nx=%d nu=%d np=%d, %s; built-in tasks: %zu\n", problem.name().c_str(),
              problem.horizon(), problem.nx(), problem.nu(), problem.np(), check.Summary().c_str(),
              ocp::tasks::AllTasks().size());
  // Solve it with PDDP (stiffness free) and with Ipopt on the transcription: same optimum.
  const ocp::SolveReport pddp = ocp::PddpSolver(problem).Solve();
  const ocp::SolveReport ipopt = ocp::IpoptSolver(problem).Solve();
  // Twice the horizon at the same step, seeded with that solution and its LQ tail.
  ocp::ProblemDefinition longer_def = def;
  longer_def.stages.assign(40, ocp::Stage{dynamics, cost});
  const ocp::SolveReport longer = ocp::PddpSolver(ocp::ExtendedStart(ocp::Problem(longer_def), pddp)).Solve();
  std::printf("%s\n%s\nT=40 from the T=20 solution: %s\n", pddp.BriefReport().c_str(), ipopt.BriefReport().c_str(),
              longer.BriefReport().c_str());
  const bool ok = check.first_order_error < 1e-6 && check.second_order_error < 1e-4 &&
                  ocp::tasks::AllTasks().size() >= 5 && pddp.status == ocp::SolveStatus::kConverged &&
                  ipopt.status == ocp::SolveStatus::kConverged && std::abs(pddp.cost - ipopt.cost) < 1e-6 * pddp.cost &&
                  longer.status == ocp::SolveStatus::kConverged;
  return ok ? 0 : 1;
}
