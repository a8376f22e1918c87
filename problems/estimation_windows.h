// Estimation tasks: moving-horizon estimation windows, stated once as an EstimationWindow
// (least_squares_form.h) and offered to every solver through the window's shooting form
// (θ' = (θ, x_0), u = w; LeastSquaresForm::ShootingProblem), which also carries the window itself
// so that the least-squares solvers (ceres, ceres-single-shooting) take the same task.
//
// The data are synthetic, generated here from a fixed seed, so that every run and every
// machine sees the same window; θ_true is the data's θ (the answer on noiseless data):
//   pendulum_window: the pendulum of pendulum.h (RK4, Δt = 0.05 s) from x_0 = (0.4, −0.2) under
//     the known torque u_t = 2 sin(0.3 t) + cos(0.7 t); θ_true = (m, l, b) = (1, 1, 0.1); both
//     states measured at every stage with noise σ = 0.01 (seed 7); W_y = 10, W_w = 100, no
//     arrival cost; guess θ = (1.3, 0.8, 0.3); θ ∈ [0.1, 10] × [0.2, 5] × [0, 2].
//   cartpole_window: the cart-pole of cartpole.h (RK4, Δt = 0.02 s) from x_0 = (0, 0.4, 0, 0)
//     under u_t = 4 sin(0.2 t) + 2 cos(0.53 t); θ_true = (m_c, m_p, l) = (1, 0.1, 0.5); all four
//     states measured, σ = 0.01 (seed 11); W_y = 10, W_w = 100; guess θ = (1.3, 0.15, 0.4);
//     θ ∈ [0.1, 10] × [0.01, 5] × [0.05, 2].
//   quadrotor_window: the quadrotor of quadrotor.h (RK4, Δt = 0.02 s) from rest at (0, 0, 1) m
//     under known thrusts: the hover thrust ±10 % (sin 1.7 t) and roll, pitch and yaw
//     differentials 0.02 cos 3t, 0.02 cos 2.3t, 0.1 cos 1.1t [N]; θ_true = (m, l, Ixx, Iyy, Izz)
//     = (0.6, 0.225, 5.5e-3, 5.2e-3, 9.5e-3) (a payload on the nominal airframe); all 12 states
//     measured, σ = 0.01 (seed 13); W_y = 10, W_w = 100; guess θ = the nominal airframe
//     (Luukkonen 2011). The thrust differentials see only l/Ixx and l/Iyy, so the arm length
//     carries a prior: θ̄ = nominal, W_θ = 1e3 on l (a ruler's 1 mm), none on the rest.
//   cartpole_mpc_window: a window cut from a closed loop — the adaptive-MPC cartpole scenario
//     (plant θ = (1, 0.4, 0.8), RK4, Δt = 0.05 s) swinging up and balancing under Ceres MHE +
//     DDP with measurement noise σ = 0.01, 220 steps (data/cartpole_closed_loop.csv, written
//     by bench/closed_loop_data.cpp): the last H steps (default 50), with the applied controls
//     known; the scenario's MHE weights (W_y = W_w = 100) and its first window's prior (θ̄ = the
//     controllers' belief (1, 0.1, 0.5), W_θ = 0.1). Late windows see a balanced pole, which
//     says little about θ: the prior then matters, as in the closed loop.
//   alpha_pinene: the COPS α-pinene fit (alpha_pinene.h, data/alpha_pinene.csv; published sum
//     of squares 19.872 = twice the cost); 367 stages of about 100 min by default, a horizon
//     shares that many among the sample intervals (the data's span stays).
// The synthetic windows start every solver from the measured trajectory
// (EstimationWindow::start_from_measurements), as MHE does: on the cart-pole at H = 200 that cut
// PDDP from 120 iterations to 7, Ipopt from 50 to 6, the SQP from 30 to 5.
// The horizon option is the window length H at a fixed Δt (0: the default, 50 and 100): what an
// MHE user varies, so time per window against H is the scaling measured (unlike the control
// tasks, whose horizon refines a fixed final time). The integrator option discretises the model,
// and the synthetic data are generated with the same discretisation (exact for the model).
#pragma once

#include <string>

#include "ocp/least_squares_form.h"
#include "problems/task_options.h"

namespace ocp::tasks {

struct EstimationWindowOptions {
  int horizon = 0;        // H; 0 = the task's default
  Integrator integrator = Integrator::kRK4;  // the model's discretisation (the data are generated with it)
  double noise = 0.01;    // σ of the measurement noise (0: exact data)
  unsigned seed = 0;      // 0 = the task's own seed
};

EstimationWindow MakePendulumWindow(const EstimationWindowOptions& options = {});
EstimationWindow MakeCartpoleWindow(const EstimationWindowOptions& options = {});
EstimationWindow MakeQuadrotorWindow(const EstimationWindowOptions& options = {});
// The last `horizon` steps of the closed-loop data (0: 50). The data's plant is RK4; another
// integrator is a model that does not match it (the fit then measures the discretisation
// error). csv_path empty: the repository's data file.
EstimationWindow MakeCartpoleClosedLoopWindow(int horizon = 0, Integrator integrator = Integrator::kRK4,
                                              const std::string& csv_path = "");

// The tasks (the windows' shooting forms; their least_squares_window() is the window).
Problem MakePendulumWindowTask(const TaskOptions& options = {});
Problem MakeCartpoleWindowTask(const TaskOptions& options = {});
Problem MakeQuadrotorWindowTask(const TaskOptions& options = {});
Problem MakeCartpoleClosedLoopWindowTask(const TaskOptions& options = {});
Problem MakeAlphaPineneTask(const TaskOptions& options = {});
Problem MakeGasOilTask(const TaskOptions& options = {});
Problem MakeMethanolTask(const TaskOptions& options = {});
Problem MakeMarineTask(const TaskOptions& options = {});

}  // namespace ocp::tasks
