// The backward pass (and ReducedGradient's two recursions) on compile-time sizes: the same steps
// as the dynamic ones (pddp_workspace.cpp, equations in pddp_solver.h), with Q, V and the gains
// in fixed-size Eigen types on the stack, so a stage costs what a bare fixed-size Riccati step
// costs plus the cost expansion and the control QP. Instantiated for the built-in tasks' (nx, nu, npo); any other
// size runs the dynamic steps. Where a control bound is active at the unconstrained minimiser of
// Q_uu + μI (or that matrix is not positive definite), the stage falls back to the dynamic box QP.
#pragma once

#include "pddp_workspace.h"

namespace ocp::pddp {

// If (w.nx, w.nu, w.npo) has an instantiation, runs the backward pass on it, stores whether it
// completed (BackwardPass's return value) in *completed and returns true; otherwise returns false
// and does nothing.
bool FixedSizeBackwardPass(const Problem& problem, double mu, Workspace& w, bool* completed);
// If (w.nx, w.nu, w.npo) has an instantiation, runs ReducedGradient on it and returns true;
// otherwise returns false and does nothing.
bool FixedSizeReducedGradient(const Problem& problem, Workspace& w);

}  // namespace ocp::pddp
