# The constrained DDP (ocp::AlDdpSettings, solver al-ddp): the friction pyramid, the f_z bounds, the
# kinematic limit and the height bound held by an augmented Lagrangian around our FDDP (whose line search
# and regularisation are the ddp section's). Every key is optional; an unknown key is an error. docs/al-ddp.md.
max_iterations: 10            # per warm update, all outer iterations together; an iteration: one FDDP backward pass with its derivatives and line search
cold_max_iterations: 50       # the same for a cold start
deadline: 0.02                # s per warm update (0: none): an iteration budget on the model clock, a time limit on the wall clock
cold_deadline: 0.1            # s for a cold start
time_model:                   # declared compute time, setup + per_iteration × iterations (s)
  setup: 2.5e-4
  per_iteration: 5.0e-5
stationarity_tolerance: 1.0e-9  # on Σ‖Q_u‖² of the augmented problem
violation_tolerance: 1.0e-7   # on |max(g, −λ/ρ)| per row (N for friction, m² for kinematic rows)
inner_tolerance: 1.0e-4       # the inner solves' Σ‖Q_u‖² tolerance at the first outer iteration, ×0.1 at each after it
penalty_init:                 # ρ at a cold start (then the last update's, decayed by penalty_growth per update)
  friction: 10.0              # per N²
  kinematic: 100.0            # per m⁴
  height: 1000.0              # per m²
penalty_max:                  # ρ_max: larger ones leave the inner Newton steps badly scaled
  friction: 1.0e4
  kinematic: 1.0e4
  height: 1.0e6
penalty_growth: 10            # ρ × this when a family's violation stalls
progress: 0.25                # ... i.e. does not fall below this fraction of the last outer iteration's
multiplier_max:               # λ_max: an unreachable row becomes an exact ℓ1 penalty of this weight (least-violation)
  friction: 1.0e8             # per N: never reached by a plan
  kinematic: 1.0e4            # per m²: Ipopt's elastic_weight
  height: 2.0e4               # per m: Ipopt's height_elastic_weight
