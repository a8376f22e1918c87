# The MuJoCo ant (tangent-space state, MuJoCo's transition differences, no second derivatives):
# the shooting solvers run Gauss-Newton, Ipopt and the SQP a constrained Gauss-Newton Hessian
# (transcription_form.h), 200 iterations at most; ant_soft is the same task with softened
# contacts and joint limits (problems/ant.h: AntSmoothContacts). One timed run each: a run takes
# seconds to a minute. bash scripts/run.sh runs it when the build has MuJoCo.
name: ant
repeats: 1
warmup: false
output: results/ant.csv
history: results/ant_history.csv
runs:
  - task: ant
    solvers: [ddp, ilqr, pddp, ipopt, sqp]
    set: [ipopt.max_iterations=200, sqp.max_iterations=200]
  # MuJoCo's differences are where derivative threads pay (PddpOptions::threads).
  - task: ant
    solvers: [ddp]
    set: [ddp.threads=2]
  - task: ant_soft
    solvers: [ddp, ipopt]
    set: [ipopt.max_iterations=200]
