# A short walk for the memcheck test (scripts/test-memcheck.sh): the start-up hold, then a few MPC
# updates of each solver's plan in the walking loop. Ipopt is the primary, DDP its fallback.
scenario: forward
time_scale: 0.1
duration: 0.3
controller:
  solver: ipopt
  hold: 0.1
