# The project's study: the same closed loop with the DDP penalty MPC at a sweep of penalty weights
# against the Ipopt hard-constraint MPC, on a slippery floor (friction 0.45, the controller told 0.4).
name: constraint-vs-penalty
description: >-
  Forward scenario at 0.6 × its time (harder accelerations) on a floor of friction 0.45, the MPCs and the
  WBC told mu = 0.4; the DDP penalty weights scaled together by s = 0.01 … 100 (friction 10 s N⁻²,
  kinematic limit 1.5 s) against Ipopt's hard constraints and the constrained DDP's augmented
  Lagrangian: friction-cone and kinematic-limit violation of
  the planned forces and footholds, the applied (Bullet) forces' cone violation, foot slip per step,
  tracking error and solve time.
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
  - {controller.solver: al-ddp}
  - {controller.solver: ddp, controller.ocp.friction_weight: 0.1, controller.ocp.kinematic_weight: 0.015}
  - {controller.solver: ddp, controller.ocp.friction_weight: 1, controller.ocp.kinematic_weight: 0.15}
  - {controller.solver: ddp, controller.ocp.friction_weight: 10, controller.ocp.kinematic_weight: 1.5}
  - {controller.solver: ddp, controller.ocp.friction_weight: 100, controller.ocp.kinematic_weight: 15}
  - {controller.solver: ddp, controller.ocp.friction_weight: 1000, controller.ocp.kinematic_weight: 150}
