# Issue 14, regime 1: floors slippery enough, and accelerations hard enough, that the cone binds. The footstep MPC solved by Ipopt (hard
# cone) against DDP (the cone as a penalty) at three penalty scales and at Ipopt's compute, the MPC and
# the WBC told the true friction, or an over-estimate; four sensor-noise seeds per cell.
name: binding-friction
description: >-
  Forward scenario at 0.25 × its time (to 0.8 m/s with accelerations near 1.2 m/s²) on floors of
  friction 0.08 to 0.8, the MPC and the WBC told the true value (or, in the last two regimes, twice the
  true value); Ipopt with the hard friction pyramid against DDP with its penalty at 0.1 ×, 1 × and
  10 × the default weights, and at the default weights with Ipopt's compute (120 iterations, 5 ms
  modelled); four sensor-noise seeds per cell: survival, slip, cone violation planned and applied,
  tracking, torque.
figures: binding
base:
  scenario: forward
  time_scale: 0.25
  controller:
    variant: footsteps
grid:
  sim.noise.seed: [1, 2, 3, 4]
cases:
  regime:
    - {_label: "mu 0.08", sim.ground.lateral_friction: 0.08, controller.ocp.mu: 0.08, controller.wbc.mu: 0.08}
    - {_label: "mu 0.1", sim.ground.lateral_friction: 0.1, controller.ocp.mu: 0.1, controller.wbc.mu: 0.1}
    - {_label: "mu 0.15", sim.ground.lateral_friction: 0.15, controller.ocp.mu: 0.15, controller.wbc.mu: 0.15}
    - {_label: "mu 0.2", sim.ground.lateral_friction: 0.2, controller.ocp.mu: 0.2, controller.wbc.mu: 0.2}
    - {_label: "mu 0.3", sim.ground.lateral_friction: 0.3, controller.ocp.mu: 0.3, controller.wbc.mu: 0.3}
    - {_label: "mu 0.5", sim.ground.lateral_friction: 0.5, controller.ocp.mu: 0.5, controller.wbc.mu: 0.5}
    - {_label: "mu 0.8", sim.ground.lateral_friction: 0.8, controller.ocp.mu: 0.8, controller.wbc.mu: 0.8}
    - {_label: "mu 0.1 told 0.2", sim.ground.lateral_friction: 0.1, controller.ocp.mu: 0.2, controller.wbc.mu: 0.2}
    - {_label: "mu 0.15 told 0.3", sim.ground.lateral_friction: 0.15, controller.ocp.mu: 0.3, controller.wbc.mu: 0.3}
  mpc:
    - {_label: "ipopt (hard)", controller.solver: ipopt}
    - {_label: "ddp x0.1", controller.solver: ddp, controller.ocp.friction_weight: 1, controller.ocp.kinematic_weight: 0.15}
    - {_label: "ddp x1", controller.solver: ddp}
    - {_label: "ddp x10", controller.solver: ddp, controller.ocp.friction_weight: 100, controller.ocp.kinematic_weight: 15}
    - {_label: "ddp x1 at Ipopt's compute", controller.solver: ddp, controller.ddp.max_iterations: 120, controller.ddp.stop_tolerance: 1.0e-14}
