# The MuJoCo ant (black-box step, finite-difference Jacobians): the shooting solvers (Gauss-Newton,
# the model has no second derivatives) and Ipopt with a limited-memory quasi-Newton Hessian, as
# the issue asks, reported as they end. One timed run each: a run takes tens of seconds.
# bash scripts/run.sh runs it when the build has MuJoCo.
name: ant
repeats: 1
warmup: false
output: results/ant.csv
history: results/ant_history.csv
runs:
  - task: ant
    solvers: [ddp, pddp, ipopt]
    set: [ipopt.exact_hessian=false, ipopt.max_iterations=100]
  # Finite-difference Jacobians through MuJoCo are where derivative threads pay (PddpOptions::threads).
  - task: ant
    solvers: [ddp]
    set: [ddp.threads=2]
