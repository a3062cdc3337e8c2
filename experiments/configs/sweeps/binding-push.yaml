# Issue 14, regime 3: lateral pushes on a slippery floor, where the recovery steps need the cone's edge.
# Ipopt (hard) against DDP at three penalty scales and at Ipopt's compute; 4 seeds × 2 push timings per cell.
name: binding-push
description: >-
  Trotting in place on a floor of friction 0.3 (the controllers told 0.3), a lateral impulse on the base
  of 2, 3 or 4 N·s at mid-stance (1.57 s) or just after a touchdown (1.705 s), pooled; Ipopt with the hard friction pyramid against DDP with its
  penalty at 0.1 ×, 1 × and 10 × the default weights and at the default weights with Ipopt's compute;
  four sensor-noise seeds × two push timings per cell: survival, slip, cone violation planned and applied.
figures: binding
base:
  scenario: stand
  duration: 3.0
  sim: {ground: {lateral_friction: 0.3}}
  controller:
    variant: footsteps
    ocp: {mu: 0.3}
    wbc: {mu: 0.3}
grid:
  sim.noise.seed: [1, 2, 3, 4]
cases:
  regime:  # each impulse at two gait phases, pooled: mid-stance of FL + HR (1.57 s), just after the FR + HL touchdown (1.705 s)
    - {_label: "push 2 N s", sim.pushes: [{time: 1.57, impulse: [0, 2, 0]}]}
    - {_label: "push 2 N s", sim.pushes: [{time: 1.705, impulse: [0, 2, 0]}]}
    - {_label: "push 3 N s", sim.pushes: [{time: 1.57, impulse: [0, 3, 0]}]}
    - {_label: "push 3 N s", sim.pushes: [{time: 1.705, impulse: [0, 3, 0]}]}
    - {_label: "push 4 N s", sim.pushes: [{time: 1.57, impulse: [0, 4, 0]}]}
    - {_label: "push 4 N s", sim.pushes: [{time: 1.705, impulse: [0, 4, 0]}]}
  mpc:
    - {_label: "ipopt (hard)", controller.solver: ipopt}
    - {_label: "ddp x0.1", controller.solver: ddp, controller.ocp.friction_weight: 1, controller.ocp.kinematic_weight: 0.15}
    - {_label: "ddp x1", controller.solver: ddp}
    - {_label: "ddp x10", controller.solver: ddp, controller.ocp.friction_weight: 100, controller.ocp.kinematic_weight: 15}
    - {_label: "ddp x1 at Ipopt's compute", controller.solver: ddp, controller.ddp.max_iterations: 120, controller.ddp.stop_tolerance: 1.0e-14}
