# The project's study: the same closed loop with the DDP penalty MPC at a sweep of friction-penalty
# weights against the Ipopt hard-constraint MPC, on a slippery floor where the cone binds.
name: constraint-vs-penalty
description: >-
  Forward scenario at 0.6 × its time (harder accelerations) on a floor of friction 0.45, the MPCs and the
  WBC told mu = 0.4: friction-cone violation of the planned and applied forces, foot slip per step in
  Bullet, kinematic-limit violation, tracking error and solve time, DDP penalty weights 0.1 … 1000
  against Ipopt's hard constraints.
figures: penalty
base:
  scenario: forward
  time_scale: 0.6
  sim: {ground: {lateral_friction: 0.45}}
  controller:
    variant: footsteps
    ocp: {mu: 0.4}
    wbc: {mu: 0.4}
cases:
  - {controller.solver: ipopt}
  - {controller.solver: ddp, controller.ocp.friction_weight: 0.1}
  - {controller.solver: ddp, controller.ocp.friction_weight: 1}
  - {controller.solver: ddp, controller.ocp.friction_weight: 10}
  - {controller.solver: ddp, controller.ocp.friction_weight: 100}
  - {controller.solver: ddp, controller.ocp.friction_weight: 1000}
