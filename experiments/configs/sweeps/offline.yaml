# Offline trajectory generation: each scenario planned once, whole, by Ipopt (footstep variant, every
# foothold free), then tracked in Bullet by the closed loop with the plan's velocities as its reference.
name: offline
description: >-
  The forward and S-curve scenarios planned offline by the hard-constraint NLP and walked in Bullet with
  the footstep MPC (both solvers); the plan is in each run's offline/ folder, and the summary reports
  how far the base's path strays from the planned CoM path.
figures: none
base: {scenario: offline, controller: {variant: footsteps}}
grid:
  offline_scenario: [forward, s-curve]
  controller.solver: [ddp, ipopt]
