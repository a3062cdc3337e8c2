# A closed-loop walk (experiments::WalkConfig). Every key is optional; an unknown key is an error.
# Sections left out take the defaults of wbc/configs/controller.yaml and sim/configs/default.yaml.
scenario: forward        # forward | s-curve | stand | turn (in place, 3 revolutions) | offline | custom (then knots: [{t: 0, vx: 0}, {t: 2, vx: 0.3}, ...])
time_scale: 1.0          # knot times × this (< 1: a short version of the scenario)
duration: 0              # s of walking; 0: the scenario's own (last knot + 1 s)
controller:
  variant: footsteps     # linear | nonlinear | footsteps
  solver: ddp            # ddp | ipopt
