# A small sweep for the tests (and the Slurm test): trotting in place for 0.4 s with two MPCs.
name: tiny
description: Two short walks, for the tests.
figures: reproduction
base: {scenario: stand, duration: 0.4}
grid:
  controller.variant: [linear, footsteps]
