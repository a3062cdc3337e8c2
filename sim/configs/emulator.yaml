# solo12_board_emulator (sim::BoardConfig): the emulated master board and its link. Every key is
# optional; an unknown key is an error. Flags of the command line override these.
host: 127.0.0.1      # IPv4 address to listen on
port: 17001          # UDP port
latency: 0.0         # s added to every datagram, each direction
jitter: 0.0          # s: a further uniform [0, jitter] per datagram (reorders them)
loss: 0.0            # fraction of datagrams dropped, each direction
seed: 1              # of the link's draws
damping_kd: 0.1      # N·m·s/rad of the board's damping mode (Kp = 0, no feed-forward)
sim:                 # the simulated robot (sim/configs/default.yaml's keys), with Solo-12's sensor noise
  noise:
    joint_position_std: 1.0e-4
    joint_velocity_std: 0.02
    gyro_std: 1.4e-3
    accelerometer_std: 0.03
    orientation_std: 1.0e-3
    gyro_bias: [2.0e-3, -1.5e-3, 1.0e-3]
    accelerometer_bias: [0.02, -0.015, 0.02]
