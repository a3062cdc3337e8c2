# The centroidal OCP (ocp::OcpConfig): the paper's values. Every key is optional; an unknown key is an error.
dt: 0.02                 # s between nodes (the MPC runs at 50 Hz)
horizon: 24              # running nodes: one trot period of 0.48 s
mu: 0.9                  # friction coefficient assumed by the MPC (the ground has 1.0)
fz_min: 0.2              # N, stance feet
fz_max: 25               # N
kinematic_limit: 0.235   # d_lim, m: bound on |shoulder − foothold| (80 % of the leg's reach)
# weights of (x*_j − x_j)² for [x, y, z, roll, pitch, yaw, vx, vy, vz, wx, wy, wz]
state_weights: [2, 2, 10, 0.25, 0.25, 10, 0.2, 0.2, 0.2, 0, 0, 0.3]
force_weight: 5.0e-5     # ‖f_i − (0, 0, m g / n_c)‖², per component
friction_weight: 10      # DDP penalty on the friction pyramid and f_z bounds (not given by the paper)
kinematic_weight: 1.5    # DDP penalty on the kinematic limit (the authors' value)
foothold_weight: 0.5     # ℓ_r, footstep variant: footholds centred on the shoulders (not given by the paper)
heuristic: code          # code: the authors' (T_stance/2, 0.5 sqrt(h/g), h reference) | paper: eq. 11 as printed (T_swing/2, sqrt(h/g), h measured: the S-curve falls, docs/wbc.md)
heuristic_gain: 0.03     # k of the footstep heuristic (eq. 11)
heuristic_clamp: 0.25    # m, |foothold − shoulder| per axis, heuristic
foothold_height: 0.0155  # m: a foothold is the foot frame, the sphere's centre, on flat ground
height_bound: off        # off | auto: when kinematic_limit cannot be met standing at the reference height | on (docs/ocp.md#the-least-violation-profile)
height_drop: 0.03        # m: the plans' CoM stays above its reference height less this (else a plan meets a kinematic limit by crouching; the knees cannot)
height_weight: 1.0e4     # DDP penalty on the height bound, per m² (not from the paper)
