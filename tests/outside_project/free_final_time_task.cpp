// README's "Writing your own task" example: a free-final-time task with an integrated running
// cost and a terminal inequality. A cart from rest must get at least 1 m away and stop, trading
// time against effort: min t_f + ½∫u² dt, x(t_f) ≥ 1, v(t_f) = 0. Continuous optimum: for a
// given t_f the least effort is 6/t_f³, so t_f = 18^¼ and J = (4/3)·18^¼ = 2.74641.
#include <cmath>
#include <cstdio>

#include <ocp/free_final_time.h>
#include <ocp/solvers/solver_registry.h>

struct Cart {  // physical time: ẋ = v, v̇ = u
  static constexpr int kNx = 2, kNu = 1, kNp = 0;
  template <class T> void operator()(const T* x, const T* u, const T*, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0];
  }
};
struct Effort {  // ℓ = ½u² per second
  static constexpr int kNx = 2, kNu = 1, kNp = 0;
  template <class T> T operator()(const T*, const T* u, const T*) const { return 0.5 * u[0] * u[0]; }
};
struct FarEnough {  // h = 1 − x(t_f) ≤ 0, θ = (t_f)
  static constexpr int kNc = 1, kNx = 2, kNp = 1;
  template <class T> void operator()(const T* x, const T*, T* h) const { h[0] = 1.0 - x[0]; }
};
struct Stopped {  // c = v(t_f) = 0
  static constexpr int kNc = 1, kNx = 2, kNp = 1;
  template <class T> void operator()(const T* x, const T*, T* c) const { c[0] = x[1]; }
};

int main() {
  ocp::ProblemDefinition def;
  def.name = "cart_time_and_effort";
  def.stages = ocp::FreeFinalTimeStages(Cart{}, Effort{}, ocp::Integrator::kRK4, 100);  // θ = (t_f)
  def.terminal_cost = ocp::MakeAutoDiffTerminalCost(ocp::FinalTimeCost<2, 1>{});
  def.terminal_inequality = ocp::MakeAutoDiffTerminalConstraint(FarEnough{});
  def.terminal_constraint = ocp::MakeAutoDiffTerminalConstraint(Stopped{});
  def.x0 = ocp::Vector::Zero(2);
  def.theta = ocp::Vector::Constant(1, 1.0);  // guess t_f = 1 s
  def.theta_bounds = ocp::Bounds::Box(ocp::Vector::Constant(1, 0.1), ocp::Vector::Constant(1, 10.0));
  const ocp::Problem problem(def);

  const double final_time = std::pow(18.0, 0.25), optimum = 4.0 / 3.0 * final_time;
  bool ok = true;
  for (const char* solver : {"pddp-al", "ipopt", "sqp"}) {
    const ocp::SolveReport r = ocp::RunSolver(solver, problem);
    std::printf("%s; t_f = %.6f (continuous: t_f = %.6f, J = %.6f)\n", r.BriefReport().c_str(), r.theta[0],
                final_time, optimum);
    ok = ok && r.status == ocp::SolveStatus::kConverged && std::abs(r.cost - optimum) < 1e-3 &&
         std::abs(r.theta[0] - final_time) < 1e-3;
  }
  return ok ? 0 : 1;
}
