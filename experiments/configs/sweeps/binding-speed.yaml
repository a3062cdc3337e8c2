# Issue 14, regime 2: speeds and turn rates towards the robot's limits, where the kinematic limit and the
# cone bind. Ipopt (hard) against DDP at three penalty scales and at Ipopt's compute; four seeds per cell.
name: binding-speed
description: >-
  Custom scenarios on the default floor (friction 1.0, the controllers told 0.9): forward to 1.0, 1.3, 1.6
  and 1.9 m/s (2 s ramps, 3 s held), and turning in place at 2, 3 and 4 rad/s; Ipopt with hard kinematic and
  cone constraints against DDP with penalties at 0.1 ×, 1 × and 10 × the default weights and at the
  default weights with Ipopt's compute; four sensor-noise seeds per cell.
figures: binding
base:
  scenario: custom
  knots: [{t: 0, vx: 0}, {t: 1, vx: 0}]
  controller:
    variant: footsteps
grid:
  sim.noise.seed: [1, 2, 3, 4]
cases:
  regime:
    - {_label: "vx 1.0", knots: [{t: 0, vx: 0}, {t: 2, vx: 1.0}, {t: 5, vx: 1.0}, {t: 7, vx: 0}]}
    - {_label: "vx 1.3", knots: [{t: 0, vx: 0}, {t: 2, vx: 1.3}, {t: 5, vx: 1.3}, {t: 7, vx: 0}]}
    - {_label: "vx 1.6", knots: [{t: 0, vx: 0}, {t: 2, vx: 1.6}, {t: 5, vx: 1.6}, {t: 7, vx: 0}]}
    - {_label: "vx 1.9", knots: [{t: 0, vx: 0}, {t: 2, vx: 1.9}, {t: 5, vx: 1.9}, {t: 7, vx: 0}]}
    - {_label: "wz 2", knots: [{t: 0, wz: 0}, {t: 1, wz: 2.0}, {t: 4, wz: 2.0}, {t: 5, wz: 0}]}
    - {_label: "wz 3", knots: [{t: 0, wz: 0}, {t: 1, wz: 3.0}, {t: 4, wz: 3.0}, {t: 5, wz: 0}]}
    - {_label: "wz 4", knots: [{t: 0, wz: 0}, {t: 1, wz: 4.0}, {t: 4, wz: 4.0}, {t: 5, wz: 0}]}
  mpc:
    - {_label: "ipopt (hard)", controller.solver: ipopt}
    - {_label: "ddp x0.1", controller.solver: ddp, controller.ocp.friction_weight: 1, controller.ocp.kinematic_weight: 0.15}
    - {_label: "ddp x1", controller.solver: ddp}
    - {_label: "ddp x10", controller.solver: ddp, controller.ocp.friction_weight: 100, controller.ocp.kinematic_weight: 15}
    - {_label: "ddp x1 at Ipopt's compute", controller.solver: ddp, controller.ddp.max_iterations: 120, controller.ddp.stop_tolerance: 1.0e-14}
