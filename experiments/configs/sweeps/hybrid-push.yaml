# The hybrid against its fallback: trotting in place, one impulse on the base at one of 8 phases of the
# 0.48 s trot (every 0.06 s from the FL + HR mid-stance at 1.57 s), lateral (+y) or forward (+x), of 1.5
# to 3.5 N·s; the footstep MPC with DDP alone and with Ipopt in front of the same DDP (its fallback).
# Ipopt-with-fallback must survive every cell the DDP MPC survives. The Ipopt MPC's recovery start was
# chosen on the disjoint pushes of hybrid-push-tuning; report: scripts/hybrid-report.py.
name: hybrid-push
description: >-
  Trotting in place, an impulse of 1.5, 2, 2.5, 3 or 3.5 N·s on the base, lateral or forward, at one
  of 8 phases of the trot; the footstep MPC with DDP alone and with Ipopt and its DDP fallback: which
  cells each survives.
base:
  scenario: stand
  duration: 3.0
  controller: {variant: footsteps}
grid:
  controller.solver: [ddp, ipopt]
cases:
  push:
    - {_label: "lateral 1.5 N s, phase 0", sim.pushes: [{time: 1.57, impulse: [0, 1.5, 0]}]}
    - {_label: "lateral 2 N s, phase 0", sim.pushes: [{time: 1.57, impulse: [0, 2, 0]}]}
    - {_label: "lateral 2.5 N s, phase 0", sim.pushes: [{time: 1.57, impulse: [0, 2.5, 0]}]}
    - {_label: "lateral 3 N s, phase 0", sim.pushes: [{time: 1.57, impulse: [0, 3, 0]}]}
    - {_label: "lateral 3.5 N s, phase 0", sim.pushes: [{time: 1.57, impulse: [0, 3.5, 0]}]}
    - {_label: "lateral 1.5 N s, phase 1", sim.pushes: [{time: 1.63, impulse: [0, 1.5, 0]}]}
    - {_label: "lateral 2 N s, phase 1", sim.pushes: [{time: 1.63, impulse: [0, 2, 0]}]}
    - {_label: "lateral 2.5 N s, phase 1", sim.pushes: [{time: 1.63, impulse: [0, 2.5, 0]}]}
    - {_label: "lateral 3 N s, phase 1", sim.pushes: [{time: 1.63, impulse: [0, 3, 0]}]}
    - {_label: "lateral 3.5 N s, phase 1", sim.pushes: [{time: 1.63, impulse: [0, 3.5, 0]}]}
    - {_label: "lateral 1.5 N s, phase 2", sim.pushes: [{time: 1.69, impulse: [0, 1.5, 0]}]}
    - {_label: "lateral 2 N s, phase 2", sim.pushes: [{time: 1.69, impulse: [0, 2, 0]}]}
    - {_label: "lateral 2.5 N s, phase 2", sim.pushes: [{time: 1.69, impulse: [0, 2.5, 0]}]}
    - {_label: "lateral 3 N s, phase 2", sim.pushes: [{time: 1.69, impulse: [0, 3, 0]}]}
    - {_label: "lateral 3.5 N s, phase 2", sim.pushes: [{time: 1.69, impulse: [0, 3.5, 0]}]}
    - {_label: "lateral 1.5 N s, phase 3", sim.pushes: [{time: 1.75, impulse: [0, 1.5, 0]}]}
    - {_label: "lateral 2 N s, phase 3", sim.pushes: [{time: 1.75, impulse: [0, 2, 0]}]}
    - {_label: "lateral 2.5 N s, phase 3", sim.pushes: [{time: 1.75, impulse: [0, 2.5, 0]}]}
    - {_label: "lateral 3 N s, phase 3", sim.pushes: [{time: 1.75, impulse: [0, 3, 0]}]}
    - {_label: "lateral 3.5 N s, phase 3", sim.pushes: [{time: 1.75, impulse: [0, 3.5, 0]}]}
    - {_label: "lateral 1.5 N s, phase 4", sim.pushes: [{time: 1.81, impulse: [0, 1.5, 0]}]}
    - {_label: "lateral 2 N s, phase 4", sim.pushes: [{time: 1.81, impulse: [0, 2, 0]}]}
    - {_label: "lateral 2.5 N s, phase 4", sim.pushes: [{time: 1.81, impulse: [0, 2.5, 0]}]}
    - {_label: "lateral 3 N s, phase 4", sim.pushes: [{time: 1.81, impulse: [0, 3, 0]}]}
    - {_label: "lateral 3.5 N s, phase 4", sim.pushes: [{time: 1.81, impulse: [0, 3.5, 0]}]}
    - {_label: "lateral 1.5 N s, phase 5", sim.pushes: [{time: 1.87, impulse: [0, 1.5, 0]}]}
    - {_label: "lateral 2 N s, phase 5", sim.pushes: [{time: 1.87, impulse: [0, 2, 0]}]}
    - {_label: "lateral 2.5 N s, phase 5", sim.pushes: [{time: 1.87, impulse: [0, 2.5, 0]}]}
    - {_label: "lateral 3 N s, phase 5", sim.pushes: [{time: 1.87, impulse: [0, 3, 0]}]}
    - {_label: "lateral 3.5 N s, phase 5", sim.pushes: [{time: 1.87, impulse: [0, 3.5, 0]}]}
    - {_label: "lateral 1.5 N s, phase 6", sim.pushes: [{time: 1.93, impulse: [0, 1.5, 0]}]}
    - {_label: "lateral 2 N s, phase 6", sim.pushes: [{time: 1.93, impulse: [0, 2, 0]}]}
    - {_label: "lateral 2.5 N s, phase 6", sim.pushes: [{time: 1.93, impulse: [0, 2.5, 0]}]}
    - {_label: "lateral 3 N s, phase 6", sim.pushes: [{time: 1.93, impulse: [0, 3, 0]}]}
    - {_label: "lateral 3.5 N s, phase 6", sim.pushes: [{time: 1.93, impulse: [0, 3.5, 0]}]}
    - {_label: "lateral 1.5 N s, phase 7", sim.pushes: [{time: 1.99, impulse: [0, 1.5, 0]}]}
    - {_label: "lateral 2 N s, phase 7", sim.pushes: [{time: 1.99, impulse: [0, 2, 0]}]}
    - {_label: "lateral 2.5 N s, phase 7", sim.pushes: [{time: 1.99, impulse: [0, 2.5, 0]}]}
    - {_label: "lateral 3 N s, phase 7", sim.pushes: [{time: 1.99, impulse: [0, 3, 0]}]}
    - {_label: "lateral 3.5 N s, phase 7", sim.pushes: [{time: 1.99, impulse: [0, 3.5, 0]}]}
    - {_label: "forward 1.5 N s, phase 0", sim.pushes: [{time: 1.57, impulse: [1.5, 0, 0]}]}
    - {_label: "forward 2 N s, phase 0", sim.pushes: [{time: 1.57, impulse: [2, 0, 0]}]}
    - {_label: "forward 2.5 N s, phase 0", sim.pushes: [{time: 1.57, impulse: [2.5, 0, 0]}]}
    - {_label: "forward 3 N s, phase 0", sim.pushes: [{time: 1.57, impulse: [3, 0, 0]}]}
    - {_label: "forward 3.5 N s, phase 0", sim.pushes: [{time: 1.57, impulse: [3.5, 0, 0]}]}
    - {_label: "forward 1.5 N s, phase 1", sim.pushes: [{time: 1.63, impulse: [1.5, 0, 0]}]}
    - {_label: "forward 2 N s, phase 1", sim.pushes: [{time: 1.63, impulse: [2, 0, 0]}]}
    - {_label: "forward 2.5 N s, phase 1", sim.pushes: [{time: 1.63, impulse: [2.5, 0, 0]}]}
    - {_label: "forward 3 N s, phase 1", sim.pushes: [{time: 1.63, impulse: [3, 0, 0]}]}
    - {_label: "forward 3.5 N s, phase 1", sim.pushes: [{time: 1.63, impulse: [3.5, 0, 0]}]}
    - {_label: "forward 1.5 N s, phase 2", sim.pushes: [{time: 1.69, impulse: [1.5, 0, 0]}]}
    - {_label: "forward 2 N s, phase 2", sim.pushes: [{time: 1.69, impulse: [2, 0, 0]}]}
    - {_label: "forward 2.5 N s, phase 2", sim.pushes: [{time: 1.69, impulse: [2.5, 0, 0]}]}
    - {_label: "forward 3 N s, phase 2", sim.pushes: [{time: 1.69, impulse: [3, 0, 0]}]}
    - {_label: "forward 3.5 N s, phase 2", sim.pushes: [{time: 1.69, impulse: [3.5, 0, 0]}]}
    - {_label: "forward 1.5 N s, phase 3", sim.pushes: [{time: 1.75, impulse: [1.5, 0, 0]}]}
    - {_label: "forward 2 N s, phase 3", sim.pushes: [{time: 1.75, impulse: [2, 0, 0]}]}
    - {_label: "forward 2.5 N s, phase 3", sim.pushes: [{time: 1.75, impulse: [2.5, 0, 0]}]}
    - {_label: "forward 3 N s, phase 3", sim.pushes: [{time: 1.75, impulse: [3, 0, 0]}]}
    - {_label: "forward 3.5 N s, phase 3", sim.pushes: [{time: 1.75, impulse: [3.5, 0, 0]}]}
    - {_label: "forward 1.5 N s, phase 4", sim.pushes: [{time: 1.81, impulse: [1.5, 0, 0]}]}
    - {_label: "forward 2 N s, phase 4", sim.pushes: [{time: 1.81, impulse: [2, 0, 0]}]}
    - {_label: "forward 2.5 N s, phase 4", sim.pushes: [{time: 1.81, impulse: [2.5, 0, 0]}]}
    - {_label: "forward 3 N s, phase 4", sim.pushes: [{time: 1.81, impulse: [3, 0, 0]}]}
    - {_label: "forward 3.5 N s, phase 4", sim.pushes: [{time: 1.81, impulse: [3.5, 0, 0]}]}
    - {_label: "forward 1.5 N s, phase 5", sim.pushes: [{time: 1.87, impulse: [1.5, 0, 0]}]}
    - {_label: "forward 2 N s, phase 5", sim.pushes: [{time: 1.87, impulse: [2, 0, 0]}]}
    - {_label: "forward 2.5 N s, phase 5", sim.pushes: [{time: 1.87, impulse: [2.5, 0, 0]}]}
    - {_label: "forward 3 N s, phase 5", sim.pushes: [{time: 1.87, impulse: [3, 0, 0]}]}
    - {_label: "forward 3.5 N s, phase 5", sim.pushes: [{time: 1.87, impulse: [3.5, 0, 0]}]}
    - {_label: "forward 1.5 N s, phase 6", sim.pushes: [{time: 1.93, impulse: [1.5, 0, 0]}]}
    - {_label: "forward 2 N s, phase 6", sim.pushes: [{time: 1.93, impulse: [2, 0, 0]}]}
    - {_label: "forward 2.5 N s, phase 6", sim.pushes: [{time: 1.93, impulse: [2.5, 0, 0]}]}
    - {_label: "forward 3 N s, phase 6", sim.pushes: [{time: 1.93, impulse: [3, 0, 0]}]}
    - {_label: "forward 3.5 N s, phase 6", sim.pushes: [{time: 1.93, impulse: [3.5, 0, 0]}]}
    - {_label: "forward 1.5 N s, phase 7", sim.pushes: [{time: 1.99, impulse: [1.5, 0, 0]}]}
    - {_label: "forward 2 N s, phase 7", sim.pushes: [{time: 1.99, impulse: [2, 0, 0]}]}
    - {_label: "forward 2.5 N s, phase 7", sim.pushes: [{time: 1.99, impulse: [2.5, 0, 0]}]}
    - {_label: "forward 3 N s, phase 7", sim.pushes: [{time: 1.99, impulse: [3, 0, 0]}]}
    - {_label: "forward 3.5 N s, phase 7", sim.pushes: [{time: 1.99, impulse: [3.5, 0, 0]}]}
