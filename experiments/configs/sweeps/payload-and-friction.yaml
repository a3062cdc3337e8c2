# Model errors: an unmodelled 100 g payload on the base (the paper's extra batteries) and lowered ground
# friction, footstep MPC with both solvers.
name: payload-and-friction
description: >-
  The forward scenario with 100 g on the base that the controller does not know of, and on floors of
  friction 1.0, 0.6 and 0.4 (the MPC keeps mu = 0.9).
figures: none
base: {scenario: forward, controller: {variant: footsteps}}
grid:
  controller.solver: [ddp, ipopt]
  sim.ground.lateral_friction: [1.0, 0.6, 0.4]
cases:
  - {sim.payload_mass: 0.0}
  - {sim.payload_mass: 0.1}
