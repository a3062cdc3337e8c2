# Issue 14, regime 4: kinematic limits tightened towards the stance geometry (the feet stand ~0.2 m
# from the shoulders) while walking forward at 1 m/s. Ipopt (hard) against DDP at three penalty scales
# and at Ipopt's compute; four sensor-noise seeds per cell.
name: binding-kinematic
description: >-
  Forward to 1.0 m/s (2 s ramps, 3 s held) with the kinematic limit ‖shoulder − foothold‖ ≤ d_lim at the
  default 0.235 m and tightened to 0.225, 0.215 and 0.205 m (in the MPC only: the robot is the same);
  Ipopt with the hard (elastic: least-violation when unreachable) limit against DDP with its penalty at
  0.1 ×, 1 × and 10 × the default weights and at the default weights with Ipopt's compute; four
  sensor-noise seeds per cell.
figures: binding
base:
  scenario: custom
  knots: [{t: 0, vx: 0}, {t: 2, vx: 1.0}, {t: 5, vx: 1.0}, {t: 7, vx: 0}]
  controller:
    variant: footsteps
grid:
  sim.noise.seed: [1, 2, 3, 4]
cases:
  regime:
    - {_label: "d_lim 0.235", controller.ocp.kinematic_limit: 0.235}
    - {_label: "d_lim 0.225", controller.ocp.kinematic_limit: 0.225}
    - {_label: "d_lim 0.215", controller.ocp.kinematic_limit: 0.215}
    - {_label: "d_lim 0.205", controller.ocp.kinematic_limit: 0.205}
  mpc:
    - {_label: "ipopt (hard)", controller.solver: ipopt}
    - {_label: "ddp x0.1", controller.solver: ddp, controller.ocp.friction_weight: 1, controller.ocp.kinematic_weight: 0.15}
    - {_label: "ddp x1", controller.solver: ddp}
    - {_label: "ddp x10", controller.solver: ddp, controller.ocp.friction_weight: 100, controller.ocp.kinematic_weight: 15}
    - {_label: "ddp x1 at Ipopt's compute", controller.solver: ddp, controller.ddp.max_iterations: 120, controller.ddp.stop_tolerance: 1.0e-14}
