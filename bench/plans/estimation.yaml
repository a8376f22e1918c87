# Estimation windows, the least-squares form (bash scripts/run.sh runs it): PDDP against Ipopt,
# the SQP and Ceres on the same moving-horizon window, at window lengths H = 10 to 200 (synthetic
# pendulum, cart-pole and quadrotor windows, and windows cut from a closed-loop adaptive-MPC run),
# and the COPS alpha-pinene, gas-oil, methanol and marine fits. ceres-single-shooting solves the window without process noise (its
# theta_mode is free-no-process-noise, so its cost is compared only with itself).
# bench/estimation_table.py turns the rows into results/estimation.md and a plot.
name: estimation
repeats: 3
warmup: true
output: results/estimation.csv
runs:
  - task: pendulum_window
    horizons: [10, 20, 50, 100, 200]
    solvers: [pddp, pddp-gn, ipopt, sqp, ceres, ceres-single-shooting]
  - task: cartpole_window
    horizons: [10, 20, 50, 100, 200]
    solvers: [pddp, pddp-gn, ipopt, sqp, ceres, ceres-single-shooting]
  - task: quadrotor_window
    horizons: [10, 20, 50, 100, 200]
    solvers: [pddp, pddp-gn, ipopt, sqp, ceres, ceres-single-shooting]
  - task: cartpole_mpc_window
    horizons: [10, 20, 50, 100, 200]
    solvers: [pddp, pddp-gn, ipopt, sqp, ceres, ceres-single-shooting]
  - task: alpha_pinene
    solvers: [pddp, pddp-gn, ipopt, sqp, ceres, ceres-single-shooting]
  - task: gas_oil
    solvers: [pddp, pddp-gn, ipopt, sqp, ceres, ceres-single-shooting]
  - task: methanol
    solvers: [pddp, pddp-gn, ipopt, sqp, ceres, ceres-single-shooting]
  - task: marine
    solvers: [pddp, pddp-gn, ipopt, sqp, ceres, ceres-single-shooting]
