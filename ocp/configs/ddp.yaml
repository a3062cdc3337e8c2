# Our FDDP solver (ocp::DdpSettings) inside the MPC. Every key is optional; an unknown key is an error.
max_iterations: 10          # per MPC update (the paper's value)
stop_tolerance: 1.0e-9      # on Σ‖Q_u‖², with the gaps closed
gap_tolerance: 1.0e-9       # max |gap| counted as feasible
regularization_min: 1.0e-9  # μ of Q_uu + μI after a failed factorisation (0 otherwise: exact Newton steps)
regularization_max: 1.0e9
regularization_factor: 10
accept_step: 0.1            # Armijo fraction of the expected decrease
min_step: 0.0009765625      # smallest line-search step (2^-10)
time_model:              # declared compute time of an update, setup + per_iteration × iterations (s):
  setup: 2.5e-4          #   what a simulated run takes it to cost (footstep MPC in the closed loop,
  per_iteration: 4.0e-5  #   Xeon 2.6 GHz, one core)
