// ant: a MuJoCo quadruped (data/ant.xml: spherical torso on a free joint, four two-hinge legs,
// eight motors |u| ≤ 1, ground plane with contact) as a black-box model: MuJoCo only evaluates
// the step; first derivatives come from central finite differences (FiniteDifferenceDynamics,
// relative step 1e-6 with typical magnitudes: 1 for states and controls, the nominal mass for θ),
// second-order terms are omitted (Gauss-Newton), and reports say "finite-difference".
//
//   state x = (qpos, qvel) as MuJoCo holds them: torso position (3) and orientation quaternion
//     (4), eight hinge angles; torso linear and angular velocity (6), hinge rates: nx = 15 + 14.
//     The quaternion is kept as four coordinates and MuJoCo renormalises it at every step, so the
//     radial direction is a null direction of the step: derivatives along it are zero, not wrong.
//   control u = the eight motor commands; θ = (torso mass [kg]) — the payload a controller may not
//     know; changing it scales the torso's inertia in proportion (a denser torso, same shape).
//   one stage = 5 MuJoCo steps of 0.01 s (Δt = 0.05 s).
// Thread safety: each thread evaluates on its own copy of mjModel and its own mjData.
// Task (chosen): from standing still (the XML pose settled for 2 s), move the torso to x = 0.5 m
// in T = 30 stages (1.5 s): ℓ = ½Δt[100 (x − 0.5)² + 100 y² + 10 (z − z_0)² + 0.1 ‖u‖² + 0.01 ‖qvel‖²],
// Φ = ½[1000 (x − 0.5)² + 1000 y² + 10 ‖v_torso‖²]. Nominal torso mass 2 kg.
// The horizon option sets the number of 0.05 s stages (unlike other tasks, the final time is not
// kept: the stage is a whole number of MuJoCo steps).
// Only built when MuJoCo (Debian libmujoco-dev) is found at configure time: OCP_HAVE_MUJOCO.
#pragma once

#include <memory>
#include <string>

#include "ocp/problem.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct AntConstants {
  int nq = 15, nv = 14, nu = 8;
  double torso_mass = 2.0;   // [kg], data/ant.xml
  double goal_x = 0.5;       // [m]
  int frame_skip = 5;        // MuJoCo steps per stage
  double step = 0.01;        // [s] per MuJoCo step
  int default_horizon = 30;
};

// True if this build has MuJoCo (else the functions below throw std::runtime_error).
bool HaveMujoco();

// MuJoCo's warnings ("Nan, Inf or huge value in QACC ... The simulation is unstable") since the
// last call, as one line ("MuJoCo: 3 warnings, the last: ..."), and forgets them; empty if there
// were none or the build has no MuJoCo. Loading the ant installs a process-wide handler that
// collects them, so MuJoCo writes no MUJOCO_LOG.TXT into the working directory; the CLI puts them
// in the solve's reason and its progress line.
std::string TakeMujocoWarnings();

// The black-box step (Evaluate only) for `frame_skip` MuJoCo steps per stage; the MJCF path
// defaults to the project's data/ant.xml.
std::shared_ptr<const DynamicsModel> MakeAntStep(int frame_skip = 5, const std::string& mjcf = "");
// The step with finite-difference derivatives, as the task uses it.
std::shared_ptr<const DynamicsModel> MakeAntDynamics(int frame_skip = 5, const std::string& mjcf = "");
// The standing start: the XML pose after 2 s of settling under zero control.
Vector AntStandingState(const std::string& mjcf = "");
// MuJoCo's own one-step transition derivatives (mjd_transitionFD, centered, eps) at (x, u) with
// torso mass m: A is 2nv × 2nv in MuJoCo's tangent coordinates, B is 2nv × nu.
void AntTransitionFD(const Vector& x, const Vector& u, double mass, double eps, Matrix& A, Matrix& B,
                     const std::string& mjcf = "");

// The task's costs (see above) for a goal x and the standing height z_0, θ = (torso mass) unused.
std::shared_ptr<const CostModel> MakeAntStageCost(double dt, double goal_x, double standing_height);
std::shared_ptr<const CostModel> MakeAntTerminalCost(double goal_x);

Problem MakeAnt(const TaskOptions& options = {});

}  // namespace ocp::tasks
