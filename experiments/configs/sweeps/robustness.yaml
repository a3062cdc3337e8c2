# Robustness the paper could not measure on hardware: a push of growing impulse on the base while
# trotting in place, lateral and forward, at two gait phases (mid-stance of FL+HR, 1.07 s into walking;
# just after the FR+HL touchdown, 1.205 s), per variant and solver: the largest survived impulse.
name: robustness
description: >-
  Trotting in place, an impulse on the base, lateral or forward, at mid-stance or just after a
  touchdown, growing from 0.5 to 5 N·s, for each MPC; the table lists the largest impulse each one
  survives per direction and phase.
figures: robustness
base:
  scenario: stand
  duration: 3.0
grid:
  controller.variant: [linear, nonlinear, footsteps]
  controller.solver: [ddp, ipopt]
  sim.pushes:
    - [{time: 1.57, impulse: [0, 0.5, 0]}]
    - [{time: 1.57, impulse: [0, 1, 0]}]
    - [{time: 1.57, impulse: [0, 1.5, 0]}]
    - [{time: 1.57, impulse: [0, 2, 0]}]
    - [{time: 1.57, impulse: [0, 2.5, 0]}]
    - [{time: 1.57, impulse: [0, 3, 0]}]
    - [{time: 1.57, impulse: [0, 3.5, 0]}]
    - [{time: 1.57, impulse: [0, 4, 0]}]
    - [{time: 1.57, impulse: [0, 5, 0]}]
    - [{time: 1.57, impulse: [0.5, 0, 0]}]
    - [{time: 1.57, impulse: [1, 0, 0]}]
    - [{time: 1.57, impulse: [1.5, 0, 0]}]
    - [{time: 1.57, impulse: [2, 0, 0]}]
    - [{time: 1.57, impulse: [2.5, 0, 0]}]
    - [{time: 1.57, impulse: [3, 0, 0]}]
    - [{time: 1.57, impulse: [3.5, 0, 0]}]
    - [{time: 1.57, impulse: [4, 0, 0]}]
    - [{time: 1.57, impulse: [5, 0, 0]}]
    - [{time: 1.705, impulse: [0, 0.5, 0]}]
    - [{time: 1.705, impulse: [0, 1, 0]}]
    - [{time: 1.705, impulse: [0, 1.5, 0]}]
    - [{time: 1.705, impulse: [0, 2, 0]}]
    - [{time: 1.705, impulse: [0, 2.5, 0]}]
    - [{time: 1.705, impulse: [0, 3, 0]}]
    - [{time: 1.705, impulse: [0, 3.5, 0]}]
    - [{time: 1.705, impulse: [0, 4, 0]}]
    - [{time: 1.705, impulse: [0, 5, 0]}]
    - [{time: 1.705, impulse: [0.5, 0, 0]}]
    - [{time: 1.705, impulse: [1, 0, 0]}]
    - [{time: 1.705, impulse: [1.5, 0, 0]}]
    - [{time: 1.705, impulse: [2, 0, 0]}]
    - [{time: 1.705, impulse: [2.5, 0, 0]}]
    - [{time: 1.705, impulse: [3, 0, 0]}]
    - [{time: 1.705, impulse: [3.5, 0, 0]}]
    - [{time: 1.705, impulse: [4, 0, 0]}]
    - [{time: 1.705, impulse: [5, 0, 0]}]
