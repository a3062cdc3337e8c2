# Tuning the hybrid's recovery and fallback on pushes disjoint from the evaluation grid (hybrid-push):
# phases halfway between its phases (every 0.06 s from 1.60 s), impulses between its impulses (1.75 to
# 3.25 N·s), lateral and forward. The recovery start is chosen here, then evaluated there: the
# largest recovery_deviation with ≥ 95 % of the updates of the half period after each push planned by
# Ipopt within the budget, else the one with the most (scripts/hybrid-report.py).
name: hybrid-push-tuning
description: >-
  Trotting in place, an impulse of 1.75, 2.25, 2.75 or 3.25 N·s on the base, lateral or forward, at
  one of 8 phases of the trot halfway between those of hybrid-push; the footstep MPC with DDP alone and
  with Ipopt and its DDP fallback under candidate warm-start and recovery settings.
base:
  scenario: stand
  duration: 3.0
  controller: {variant: footsteps}
cases:
  push:
    - {_label: "lateral 1.75 N s, phase 0", sim.pushes: [{time: 1.60, impulse: [0, 1.75, 0]}]}
    - {_label: "lateral 2.25 N s, phase 0", sim.pushes: [{time: 1.60, impulse: [0, 2.25, 0]}]}
    - {_label: "lateral 2.75 N s, phase 0", sim.pushes: [{time: 1.60, impulse: [0, 2.75, 0]}]}
    - {_label: "lateral 3.25 N s, phase 0", sim.pushes: [{time: 1.60, impulse: [0, 3.25, 0]}]}
    - {_label: "lateral 1.75 N s, phase 1", sim.pushes: [{time: 1.66, impulse: [0, 1.75, 0]}]}
    - {_label: "lateral 2.25 N s, phase 1", sim.pushes: [{time: 1.66, impulse: [0, 2.25, 0]}]}
    - {_label: "lateral 2.75 N s, phase 1", sim.pushes: [{time: 1.66, impulse: [0, 2.75, 0]}]}
    - {_label: "lateral 3.25 N s, phase 1", sim.pushes: [{time: 1.66, impulse: [0, 3.25, 0]}]}
    - {_label: "lateral 1.75 N s, phase 2", sim.pushes: [{time: 1.72, impulse: [0, 1.75, 0]}]}
    - {_label: "lateral 2.25 N s, phase 2", sim.pushes: [{time: 1.72, impulse: [0, 2.25, 0]}]}
    - {_label: "lateral 2.75 N s, phase 2", sim.pushes: [{time: 1.72, impulse: [0, 2.75, 0]}]}
    - {_label: "lateral 3.25 N s, phase 2", sim.pushes: [{time: 1.72, impulse: [0, 3.25, 0]}]}
    - {_label: "lateral 1.75 N s, phase 3", sim.pushes: [{time: 1.78, impulse: [0, 1.75, 0]}]}
    - {_label: "lateral 2.25 N s, phase 3", sim.pushes: [{time: 1.78, impulse: [0, 2.25, 0]}]}
    - {_label: "lateral 2.75 N s, phase 3", sim.pushes: [{time: 1.78, impulse: [0, 2.75, 0]}]}
    - {_label: "lateral 3.25 N s, phase 3", sim.pushes: [{time: 1.78, impulse: [0, 3.25, 0]}]}
    - {_label: "lateral 1.75 N s, phase 4", sim.pushes: [{time: 1.84, impulse: [0, 1.75, 0]}]}
    - {_label: "lateral 2.25 N s, phase 4", sim.pushes: [{time: 1.84, impulse: [0, 2.25, 0]}]}
    - {_label: "lateral 2.75 N s, phase 4", sim.pushes: [{time: 1.84, impulse: [0, 2.75, 0]}]}
    - {_label: "lateral 3.25 N s, phase 4", sim.pushes: [{time: 1.84, impulse: [0, 3.25, 0]}]}
    - {_label: "lateral 1.75 N s, phase 5", sim.pushes: [{time: 1.90, impulse: [0, 1.75, 0]}]}
    - {_label: "lateral 2.25 N s, phase 5", sim.pushes: [{time: 1.90, impulse: [0, 2.25, 0]}]}
    - {_label: "lateral 2.75 N s, phase 5", sim.pushes: [{time: 1.90, impulse: [0, 2.75, 0]}]}
    - {_label: "lateral 3.25 N s, phase 5", sim.pushes: [{time: 1.90, impulse: [0, 3.25, 0]}]}
    - {_label: "lateral 1.75 N s, phase 6", sim.pushes: [{time: 1.96, impulse: [0, 1.75, 0]}]}
    - {_label: "lateral 2.25 N s, phase 6", sim.pushes: [{time: 1.96, impulse: [0, 2.25, 0]}]}
    - {_label: "lateral 2.75 N s, phase 6", sim.pushes: [{time: 1.96, impulse: [0, 2.75, 0]}]}
    - {_label: "lateral 3.25 N s, phase 6", sim.pushes: [{time: 1.96, impulse: [0, 3.25, 0]}]}
    - {_label: "lateral 1.75 N s, phase 7", sim.pushes: [{time: 2.02, impulse: [0, 1.75, 0]}]}
    - {_label: "lateral 2.25 N s, phase 7", sim.pushes: [{time: 2.02, impulse: [0, 2.25, 0]}]}
    - {_label: "lateral 2.75 N s, phase 7", sim.pushes: [{time: 2.02, impulse: [0, 2.75, 0]}]}
    - {_label: "lateral 3.25 N s, phase 7", sim.pushes: [{time: 2.02, impulse: [0, 3.25, 0]}]}
    - {_label: "forward 1.75 N s, phase 0", sim.pushes: [{time: 1.60, impulse: [1.75, 0, 0]}]}
    - {_label: "forward 2.25 N s, phase 0", sim.pushes: [{time: 1.60, impulse: [2.25, 0, 0]}]}
    - {_label: "forward 2.75 N s, phase 0", sim.pushes: [{time: 1.60, impulse: [2.75, 0, 0]}]}
    - {_label: "forward 3.25 N s, phase 0", sim.pushes: [{time: 1.60, impulse: [3.25, 0, 0]}]}
    - {_label: "forward 1.75 N s, phase 1", sim.pushes: [{time: 1.66, impulse: [1.75, 0, 0]}]}
    - {_label: "forward 2.25 N s, phase 1", sim.pushes: [{time: 1.66, impulse: [2.25, 0, 0]}]}
    - {_label: "forward 2.75 N s, phase 1", sim.pushes: [{time: 1.66, impulse: [2.75, 0, 0]}]}
    - {_label: "forward 3.25 N s, phase 1", sim.pushes: [{time: 1.66, impulse: [3.25, 0, 0]}]}
    - {_label: "forward 1.75 N s, phase 2", sim.pushes: [{time: 1.72, impulse: [1.75, 0, 0]}]}
    - {_label: "forward 2.25 N s, phase 2", sim.pushes: [{time: 1.72, impulse: [2.25, 0, 0]}]}
    - {_label: "forward 2.75 N s, phase 2", sim.pushes: [{time: 1.72, impulse: [2.75, 0, 0]}]}
    - {_label: "forward 3.25 N s, phase 2", sim.pushes: [{time: 1.72, impulse: [3.25, 0, 0]}]}
    - {_label: "forward 1.75 N s, phase 3", sim.pushes: [{time: 1.78, impulse: [1.75, 0, 0]}]}
    - {_label: "forward 2.25 N s, phase 3", sim.pushes: [{time: 1.78, impulse: [2.25, 0, 0]}]}
    - {_label: "forward 2.75 N s, phase 3", sim.pushes: [{time: 1.78, impulse: [2.75, 0, 0]}]}
    - {_label: "forward 3.25 N s, phase 3", sim.pushes: [{time: 1.78, impulse: [3.25, 0, 0]}]}
    - {_label: "forward 1.75 N s, phase 4", sim.pushes: [{time: 1.84, impulse: [1.75, 0, 0]}]}
    - {_label: "forward 2.25 N s, phase 4", sim.pushes: [{time: 1.84, impulse: [2.25, 0, 0]}]}
    - {_label: "forward 2.75 N s, phase 4", sim.pushes: [{time: 1.84, impulse: [2.75, 0, 0]}]}
    - {_label: "forward 3.25 N s, phase 4", sim.pushes: [{time: 1.84, impulse: [3.25, 0, 0]}]}
    - {_label: "forward 1.75 N s, phase 5", sim.pushes: [{time: 1.90, impulse: [1.75, 0, 0]}]}
    - {_label: "forward 2.25 N s, phase 5", sim.pushes: [{time: 1.90, impulse: [2.25, 0, 0]}]}
    - {_label: "forward 2.75 N s, phase 5", sim.pushes: [{time: 1.90, impulse: [2.75, 0, 0]}]}
    - {_label: "forward 3.25 N s, phase 5", sim.pushes: [{time: 1.90, impulse: [3.25, 0, 0]}]}
    - {_label: "forward 1.75 N s, phase 6", sim.pushes: [{time: 1.96, impulse: [1.75, 0, 0]}]}
    - {_label: "forward 2.25 N s, phase 6", sim.pushes: [{time: 1.96, impulse: [2.25, 0, 0]}]}
    - {_label: "forward 2.75 N s, phase 6", sim.pushes: [{time: 1.96, impulse: [2.75, 0, 0]}]}
    - {_label: "forward 3.25 N s, phase 6", sim.pushes: [{time: 1.96, impulse: [3.25, 0, 0]}]}
    - {_label: "forward 1.75 N s, phase 7", sim.pushes: [{time: 2.02, impulse: [1.75, 0, 0]}]}
    - {_label: "forward 2.25 N s, phase 7", sim.pushes: [{time: 2.02, impulse: [2.25, 0, 0]}]}
    - {_label: "forward 2.75 N s, phase 7", sim.pushes: [{time: 2.02, impulse: [2.75, 0, 0]}]}
    - {_label: "forward 3.25 N s, phase 7", sim.pushes: [{time: 2.02, impulse: [3.25, 0, 0]}]}
  mpc:
    - {_label: "ddp", controller.solver: ddp}
    - {_label: "ipopt, no recovery", controller.solver: ipopt, controller.ipopt.recovery_deviation: 0}
    - {_label: "every warm start mu 1e-6", controller.solver: ipopt, controller.ipopt.recovery_deviation: 0, controller.ipopt.warm_options.mu_init: "1e-6"}
    - {_label: "every warm start mu 1e-5", controller.solver: ipopt, controller.ipopt.recovery_deviation: 0, controller.ipopt.warm_options.mu_init: "1e-5"}
    - {_label: "every warm start mu 1e-4", controller.solver: ipopt, controller.ipopt.recovery_deviation: 0, controller.ipopt.warm_options.mu_init: "1e-4"}
    - {_label: "every warm start mu 1e-5 push 1e-5", controller.solver: ipopt, controller.ipopt.recovery_deviation: 0, controller.ipopt.warm_options.mu_init: "1e-5", controller.ipopt.warm_options.warm_start_bound_push: "1e-5", controller.ipopt.warm_options.warm_start_bound_frac: "1e-5", controller.ipopt.warm_options.warm_start_slack_bound_push: "1e-5", controller.ipopt.warm_options.warm_start_slack_bound_frac: "1e-5", controller.ipopt.warm_options.warm_start_mult_bound_push: "1e-5"}
    - {_label: "every warm start mu 1e-4 push 1e-4", controller.solver: ipopt, controller.ipopt.recovery_deviation: 0, controller.ipopt.warm_options.mu_init: "1e-4", controller.ipopt.warm_options.warm_start_bound_push: "1e-4", controller.ipopt.warm_options.warm_start_bound_frac: "1e-4", controller.ipopt.warm_options.warm_start_slack_bound_push: "1e-4", controller.ipopt.warm_options.warm_start_slack_bound_frac: "1e-4", controller.ipopt.warm_options.warm_start_mult_bound_push: "1e-4"}
    - {_label: "every warm start mu 1e-3 push 1e-3", controller.solver: ipopt, controller.ipopt.recovery_deviation: 0, controller.ipopt.warm_options.mu_init: "1e-3", controller.ipopt.warm_options.warm_start_bound_push: "1e-3", controller.ipopt.warm_options.warm_start_bound_frac: "1e-3", controller.ipopt.warm_options.warm_start_slack_bound_push: "1e-3", controller.ipopt.warm_options.warm_start_slack_bound_frac: "1e-3", controller.ipopt.warm_options.warm_start_mult_bound_push: "1e-3"}
    - {_label: "every warm start mu 1e-2 push 1e-2", controller.solver: ipopt, controller.ipopt.recovery_deviation: 0, controller.ipopt.warm_options.mu_init: "1e-2", controller.ipopt.warm_options.warm_start_bound_push: "1e-2", controller.ipopt.warm_options.warm_start_bound_frac: "1e-2", controller.ipopt.warm_options.warm_start_slack_bound_push: "1e-2", controller.ipopt.warm_options.warm_start_slack_bound_frac: "1e-2", controller.ipopt.warm_options.warm_start_mult_bound_push: "1e-2"}
    - {_label: "every warm start adaptive mu", controller.solver: ipopt, controller.ipopt.recovery_deviation: 0, controller.ipopt.warm_options.mu_strategy: adaptive}
    - {_label: "recovery 0.05 m/s", controller.solver: ipopt, controller.ipopt.recovery_deviation: 0.05}
    - {_label: "recovery 0.1 m/s", controller.solver: ipopt, controller.ipopt.recovery_deviation: 0.1}
    - {_label: "recovery 0.2 m/s", controller.solver: ipopt, controller.ipopt.recovery_deviation: 0.2}
    - {_label: "recovery 0.4 m/s", controller.solver: ipopt, controller.ipopt.recovery_deviation: 0.4}
