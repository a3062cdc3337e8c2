# The paper's comparison (Section V-B, Fig. 7–9): both scenarios × the three MPC variants × the three
# solvers.
name: reproduction
description: >-
  The forward (to 0.8 m/s) and S-curve (±0.8 rad/s at 0.5 m/s) scenarios with the linear, nonlinear and
  footstep MPCs, each solved by our DDP (the paper's penalty form), by Ipopt (hard constraints) and by
  our constrained DDP (the same constraints by an augmented Lagrangian).
figures: reproduction
base: {}
grid:
  scenario: [forward, s-curve]
  controller.variant: [linear, nonlinear, footsteps]
  controller.solver: [ddp, ipopt, al-ddp]
