# Robustness the paper could not measure on hardware: a lateral push of growing impulse during the
# FL+HR stance of a trot in place, per variant and solver (the largest survived impulse).
name: robustness
description: >-
  Trotting in place, a lateral impulse on the base 1.07 s into walking (mid-stance of FL+HR), growing
  from 0.5 to 5 N·s, for each MPC; the table lists the largest impulse each one survives.
figures: robustness
base:
  scenario: stand
  duration: 3.0
grid:
  controller.variant: [linear, nonlinear, footsteps]
  controller.solver: [ddp, ipopt]
  sim.pushes: [[{time: 1.57, impulse: [0, 0.5, 0]}], [{time: 1.57, impulse: [0, 1.0, 0]}], [{time: 1.57, impulse: [0, 1.5, 0]}],
               [{time: 1.57, impulse: [0, 2.0, 0]}], [{time: 1.57, impulse: [0, 2.5, 0]}], [{time: 1.57, impulse: [0, 3.0, 0]}],
               [{time: 1.57, impulse: [0, 3.5, 0]}], [{time: 1.57, impulse: [0, 4.0, 0]}], [{time: 1.57, impulse: [0, 5.0, 0]}]]
