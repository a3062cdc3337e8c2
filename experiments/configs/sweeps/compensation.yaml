# Fig. 4 of the paper: the forward scenario with and without the compensation term f_comp (eq. 9).
name: compensation
description: >-
  Forward-velocity and roll/pitch oscillation of the footstep MPC (DDP) with and without f_comp.
figures: compensation
base: {scenario: forward, controller: {variant: footsteps, solver: ddp}}
grid:
  controller.wbc.compensation: [true, false]
