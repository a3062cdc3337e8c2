# A closed-loop walk (experiments::WalkConfig). Every key is optional; an unknown key is an error.
# Sections left out take the defaults of wbc/configs/controller.yaml and sim/configs/default.yaml.
scenario: forward        # forward | s-curve | stand | turn (in place, 3 revolutions) | offline | custom (then knots: [{t: 0, vx: 0}, {t: 2, vx: 0.3}, ...])
time_scale: 1.0          # knot times × this (< 1: a short version of the scenario)
duration: 0              # s of walking; 0: the scenario's own (last knot + 1 s)
offline_scenario: forward  # scenario offline: the named scenario planned whole by Ipopt, its plan then walked
offline_plan: ""         # scenario offline: a saved plan (solo12_offline_trajectory's trajectory.csv, planned for
                         # offline_scenario) walked instead of planning now; "": plan now
controller:
  variant: footsteps     # linear | nonlinear | footsteps
  solver: ddp            # ddp | ipopt
