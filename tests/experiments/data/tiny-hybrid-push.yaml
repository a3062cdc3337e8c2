# Two runs for the hybrid report's test: DDP alone and Ipopt with its fallback, one lateral push.
name: tiny-hybrid-push
description: One lateral push of 2 N·s while trotting in place, DDP alone and Ipopt with its fallback.
base:
  scenario: stand
  duration: 2.0
  controller: {variant: footsteps}
grid:
  controller.solver: [ddp, ipopt]
cases:
  push:
    - {_label: "lateral 2 N s, phase 0", sim.pushes: [{time: 1.57, impulse: [0, 2, 0]}]}
