# solo12_run (experiments::RunConfig): the controller on the wall clock against a board over UDP.
# Every key is optional; an unknown key is an error. The controller section takes wbc/configs/controller.yaml's
# keys; a real-time run needs mpc_mode: thread and timing: wall.
scenario: forward          # forward | s-curve | stand | turn | custom (then knots: [{t: 0, vx: 0}, ...])
time_scale: 1.0            # knot times × this
duration: 0                # s of walking; 0: the scenario's own (last knot + 1 s)
controller:
  variant: footsteps       # linear | nonlinear | footsteps
  solver: ddp              # ddp | ipopt (with the DDP fallback)
  mpc_mode: thread         # the MPC in its own thread, its plan taken up without blocking the tick
  timing: wall             # measured solve times, wall-clock deadlines
link:
  board_host: 127.0.0.1    # the board (or solo12_board_emulator): IPv4 address
  board_port: 17001        # its UDP port
  local_port: 0            # ours (0: any free port)
  command_timeout_ms: 20   # sent in every command: the board damps after this long without a valid one
  link_timeout: 0.05       # s without a valid sensor packet: the run stops (the board is told to damp)
  connect_timeout: 5.0     # s to wait for the board's first sensor packet
realtime:
  priority: 80             # SCHED_FIFO priority of the control thread when permitted (0: normal scheduler)
  lock_memory: true        # mlockall (needs a memlock limit; said in the summary when refused)
  watchdog: 0.015          # s: the control thread silent this long → a watchdog thread disables the board
                           # (the board re-enables at its next command; its own timeout acts at 20 ms)
