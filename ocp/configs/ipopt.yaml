# The Ipopt MPC (ocp::IpoptSettings). Options keep Ipopt's own names; one Ipopt rejects is an error.
deadline: 0.02           # s per warm-started update (the MPC period); 0: none. Model clock: an
                         #   iteration budget from time_model; wall clock (real-time runs): a time limit
cold_deadline: 0.1       # s for a cold start (first update, after a failure): it seeds the warm starts
time_model:              # declared compute time of an update, setup + per_iteration × iterations (s)
  setup: 1.0e-3          #   (footstep MPC in the closed loop with ldlt, Xeon 2.6 GHz, one core: medians
  per_iteration: 0.9e-3  #   3.6 / 4.8 / 5.4 ms at 3 / 4 / 5 iterations; MUMPS: 2.0e-3 + 2.3e-3 per iteration)
constraints: elastic     # elastic: kinematic rows with ℓ1 slacks (least violation when infeasible) | hard
elastic_weight: 1.0e4    # ρ of the slacks, per m² (above the rows' multipliers: exact when feasible)
height_elastic_weight: 2.0e4  # ρ_h of the height rows' slacks (ocp height_drop), per m: above what a crouch gains the kinematic slacks
warm_start: true         # start from the previous solution shifted one node, primal and dual
seed_mu_init: 1.0e-7     # the barrier a start from another solver's plan begins with (IpoptMpc::seed; the
                         #   controller's ipopt_start: ddp), with central bound multipliers
feasible_at_deadline: 1.0e-6  # a deadline-stopped iterate violating no constraint by more is a plan (0: never); it seeds the next update either way
lift_warm_slacks: false  # a warm start raises the elastic slacks its shift left below their rows (duals kept)
recover_after_least_violation: false  # a recovery start may follow a plan that used its slacks (crouching ones without the height bound)
options:
  tol: 1e-6
  max_iter: 100
  mu_strategy: monotone
  hessian_approximation: exact   # limited-memory does not converge on this problem
  linear_solver: ldlt            # ldlt: ours (ocp::SparseLdlt, in Ipopt's MA27 slot) | mumps: Ipopt's, the reference
  mumps_mem_percent: 10          # (with mumps)
  mumps_pivot_order: 0           # (with mumps) AMD: a cheaper analysis than the automatic choice
  fast_step_computation: yes     # no residual check and refinement of each KKT solve: same iterates here
  ma27_la_init_factor: 1.5       # (with ldlt) Ipopt's arrays over our estimate of the factor: 50 % for
  ma27_liw_init_factor: 1.5      #   delayed pivots (MA27's default 5 leaves room for its compressions)
  print_level: 0
  sb: yes
warm_options:            # added for warm-started solves
  warm_start_init_point: yes
  mu_init: 1e-7                  # below tol: a warm start converges without lowering the barrier again
  warm_start_bound_push: 1e-9
  warm_start_bound_frac: 1e-9
  warm_start_slack_bound_push: 1e-9
  warm_start_slack_bound_frac: 1e-9
  warm_start_mult_bound_push: 1e-9
recovery_deviation: 0.05 # m/s: a warm start whose measured base velocity is this far off the previous
                         #   plan's recovers (recovery_options on top of warm_options); 0: never
recovery_options:        # a larger barrier and pushes: the iterate leaves the old active set
  mu_init: 1e-4
  warm_start_bound_push: 1e-4
  warm_start_bound_frac: 1e-4
  warm_start_slack_bound_push: 1e-4
  warm_start_slack_bound_frac: 1e-4
  warm_start_mult_bound_push: 1e-4
cold_options:            # added for cold starts: our starting point and duals too (an inactive elastic
                         #   row's slack multiplier ρ, not Ipopt's 1), barrier options.mu_init (0.1 if unset)
  warm_start_init_point: yes
  warm_start_bound_push: 1e-3    # Ipopt's default warm-start pushes
  warm_start_bound_frac: 1e-3
  warm_start_slack_bound_push: 1e-3
  warm_start_slack_bound_frac: 1e-3
  warm_start_mult_bound_push: 1e-3
