// Every solver by name, with its form, and `option=value` settings applied by name: what the
// CLI, benchmark plans and users' scripts share, so that "ipopt" means the same everywhere.
//
//   shooting:       ddp, ilqr, pddp, pddp-gn, and each with -al (augmented Lagrangian)
//   transcription:  ipopt, sqp, and each with -fixed-theta
//   reduced-space:  slsqp, lbfgs, mma, and each with -fixed-theta (NLopt on J(U, θ))
//   bilevel:        bilevel-lbfgs, bilevel-slsqp, bilevel-bobyqa (NLopt on θ around DDP)
//   least-squares:  ceres, ceres-single-shooting (estimation windows only: the problem must be
//                   a LeastSquaresForm's ShootingProblem, else invalid_problem by name)
//
// Settings are the fields of the solver's options struct under their C++ names (e.g.
// max_iterations, tolerance; inner.max_iterations for the -al and bilevel solvers); the list for
// each solver is SolverOptionNames(name). Ipopt also takes any option of Ipopt's own by its
// Ipopt name (e.g. mu_init, nlp_scaling_method), typed as Ipopt registers it. Values are parsed
// strictly: a bad number, an unknown name or a setting for another solver is an error naming it.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "ocp/problem.h"
#include "ocp/solve_report.h"

namespace ocp {

struct SolverInfo {
  std::string name;         // what `--solver` takes
  std::string form;         // shooting, transcription, reduced-space, bilevel, least-squares
  std::string description;  // one line
};

// All solvers, in a fixed order.
const std::vector<SolverInfo>& AllSolvers();
// The entry of `name`; throws std::invalid_argument listing the known names.
const SolverInfo& FindSolver(const std::string& name);
// The settings `name` accepts.
std::vector<std::string> SolverOptionNames(const std::string& name);

// option → value, e.g. {"max_iterations", "200"}.
using SolverSettings = std::map<std::string, std::string>;

// Checks the settings without solving; throws std::invalid_argument naming the first bad one.
void ValidateSolverSettings(const std::string& name, const SolverSettings& settings);

// Builds solver `name` with `settings` on `problem` and solves from the problem's initial guess.
// Throws std::invalid_argument for an unknown name or a bad setting; solver failures are statuses.
SolveReport RunSolver(const std::string& name, const Problem& problem, const SolverSettings& settings = {});

}  // namespace ocp
