# The MuJoCo ant (tangent-space state, MuJoCo's transition differences, no second derivatives):
# the shooting solvers run Gauss-Newton, Ipopt and the SQP a constrained Gauss-Newton Hessian
# (transcription_form.h), 200 iterations at most; ant_soft is the same task with softened
# contacts and joint limits (problems/ant.h: AntSmoothContacts); ant_smooth replaces MuJoCo's
# contact and limit constraints by smooth forces (problems/mujoco_smooth_contact.h), so the step
# has derivatives everywhere. Without second derivatives ddp and ilqr take the same iterates
# (both Gauss-Newton), so ant_smooth runs ddp only; Ipopt runs there with its limited-memory
# Hessian (exact_hessian=false), which measured better than the constrained Gauss-Newton one.
# One timed run each: a run takes seconds to four minutes. bash scripts/run.sh runs it when the
# build has MuJoCo.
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
  # PDDP (the torso mass free) converges here given the iterations: 1118 of them, about four
  # minutes, KKT 2e-9 (measured at 65eb821); DDP (mass held at 2 kg) is still at KKT 2e-4 after
  # 1500 (another four minutes, so its row keeps the shorter budget).
  - task: ant_smooth
    solvers: [ddp]
    set: [ddp.max_iterations=200]
  - task: ant_smooth
    solvers: [pddp]
    set: [pddp.max_iterations=1500]
  - task: ant_smooth
    solvers: [ipopt]
    set: [ipopt.max_iterations=300, ipopt.exact_hessian=false]
