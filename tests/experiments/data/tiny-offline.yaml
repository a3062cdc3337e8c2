# A small offline sweep for the tests: the forward scenario at a fifth of its length planned whole by
# Ipopt, then walked for 1 s by the footstep MPC (DDP).
name: tiny-offline
description: One short offline walk, for the tests.
figures: none
base: {scenario: offline, offline_scenario: forward, time_scale: 0.2, duration: 1.0, controller: {variant: footsteps}}
grid:
  controller.solver: [ddp]
