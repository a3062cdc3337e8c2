# Issue 14, regime 5: sensor noise at 1, 3 and 10 times Solo-12's levels on a floor where the cone binds.
# Ipopt (hard) against DDP at three penalty scales and at Ipopt's compute; four noise seeds per cell.
name: binding-noise
description: >-
  Forward scenario at 0.25 × its time on a floor of friction 0.15 (the controllers told 0.15), the
  sensors' white noise at 1 ×, 3 × and 10 × Solo-12's levels (docs/sensors.md; the biases as they are); Ipopt with the hard
  friction pyramid against DDP with its penalty at 0.1 ×, 1 × and 10 × the default weights and at the
  default weights with Ipopt's compute; four noise seeds per cell.
figures: binding
base:
  scenario: forward
  time_scale: 0.25
  sim: {ground: {lateral_friction: 0.15}}
  controller:
    variant: footsteps
    ocp: {mu: 0.15}
    wbc: {mu: 0.15}
grid:
  sim.noise.seed: [1, 2, 3, 4]
cases:
  regime:
    - {_label: "noise x1", sim.noise.joint_position_std: 1.0e-4, sim.noise.joint_velocity_std: 0.02, sim.noise.gyro_std: 1.4e-3,
       sim.noise.accelerometer_std: 0.03, sim.noise.orientation_std: 1.0e-3}
    - {_label: "noise x3", sim.noise.joint_position_std: 3.0e-4, sim.noise.joint_velocity_std: 0.06, sim.noise.gyro_std: 4.2e-3,
       sim.noise.accelerometer_std: 0.09, sim.noise.orientation_std: 3.0e-3}
    - {_label: "noise x10", sim.noise.joint_position_std: 1.0e-3, sim.noise.joint_velocity_std: 0.2, sim.noise.gyro_std: 1.4e-2,
       sim.noise.accelerometer_std: 0.3, sim.noise.orientation_std: 1.0e-2}
  mpc:
    - {_label: "ipopt (hard)", controller.solver: ipopt}
    - {_label: "ddp x0.1", controller.solver: ddp, controller.ocp.friction_weight: 1, controller.ocp.kinematic_weight: 0.15}
    - {_label: "ddp x1", controller.solver: ddp}
    - {_label: "ddp x10", controller.solver: ddp, controller.ocp.friction_weight: 100, controller.ocp.kinematic_weight: 15}
    - {_label: "ddp x1 at Ipopt's compute", controller.solver: ddp, controller.ddp.max_iterations: 120, controller.ddp.stop_tolerance: 1.0e-14}
