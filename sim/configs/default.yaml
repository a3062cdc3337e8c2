# The Bullet simulation of the Solo-12 (sim::SimConfig). Every key is optional; an unknown key is an error.
control_period: 0.001      # s: one controller tick (1 kHz)
substeps: 1                # physics steps per control period; the joint PD runs at every one
gravity: [0, 0, -9.81]     # m/s², world frame
solver_iterations: 50      # Bullet constraint-solver iterations per step (at most)
solver_residual: 1.0e-10   # stop iterating below this squared impulse residual ((N·s)²)
joint_damping: 0           # viscous joint friction, N·m·s/rad (0: none)
ground:
  lateral_friction: 1.0    # Coulomb friction of the ground (the controller assumes 0.9)
  restitution: 0.0
noise:                     # sensor imperfections: white-noise standard deviations and constant biases
  joint_position_std: 0    # rad
  joint_velocity_std: 0    # rad/s
  gyro_std: 0              # rad/s
  accelerometer_std: 0     # m/s²
  orientation_std: 0       # rad
  gyro_bias: [0, 0, 0]
  accelerometer_bias: [0, 0, 0]
  seed: 1
pushes: []                 # e.g. [{time: 2.0, duration: 0.1, force: [0, 20, 0]}, {time: 3.0, impulse: [0, 1.5, 0]}]
initial_joints: [0, 0.9, -1.64, 0, 0.9, -1.64, 0, 0.9, -1.64, 0, 0.9, -1.64]   # q_init, FL FR HL HR × HAA HFE KFE
initial_height: 0          # m above standing at t = 0 (e.g. 0.05 for a drop)
payload_mass: 0            # kg on the simulated base only: a model error the controller does not know of
payload_position: [0, 0, 0]  # m, base frame
