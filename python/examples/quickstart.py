"""A first session with the Solo-12 bindings, complete and runnable: the model and RNEA, one MPC update
and its plan, and a short closed-loop walk in Bullet.

    PYTHONPATH=build/python python3 python/examples/quickstart.py [OUT_DIR]

OUT_DIR is the walk's run folder, kept (default runs/quickstart). The tests run this file
(python/tests/test_solo12.py), and solo12's module docstring is its short version.
"""
import sys

import numpy as np

import solo12

# The model (the project's URDF) and its rigid-body algorithms: NumPy in, NumPy out
model = solo12.Model()
q = model.standing_configuration()  # 19: base position, base quaternion (x, y, z, w), 12 joint angles
v = np.zeros(model.nv)              # 18: base linear and angular velocity, 12 joint velocities
a = np.zeros(model.nv)              # 18: their accelerations
tau = model.rnea(q, v, a)           # τ = M(q) a + b(q, v): at rest, what holds the robot up against gravity
print(f"rnea at rest: base force {tau[2]:.2f} N (the weight is {model.mass * 9.81:.2f} N), "
      f"joint torques up to {np.abs(tau[6:]).max():.3f} N·m")

# One MPC update (the footstep MPC, Ipopt): the robot standing, asked to walk forward at 0.3 m/s
mpc = solo12.Mpc("footsteps", "ipopt")
x0 = np.zeros(12)                   # the centroidal state [p, rpy, v, ω]
x0[2] = mpc.com_height              # the CoM at its nominal height, level, at rest
feet = mpc.shoulders.copy()         # 4 × 3: FL, FR, HL, HR in the world, under the shoulders ...
feet[:, 2] = 0.0155                 # ... on the ground (the foot spheres' centres, a radius above z = 0)
reference = (0.3, 0.0, 0.0)         # v* = (vx, vy, wz)
plan = mpc.update(x0, feet, reference)
assert plan["ok"], plan["status"]
forces = plan["force_trajectory"]   # N × 4 × 3: every foot's force at every node of the horizon (N)
now = plan["forces"]                # 4 × 3: the first node's (the ones the robot applies now) = forces[0]
states = plan["states"]             # (N + 1) × 12: the planned centroidal states
print(f"plan: {plan['status']} after {plan['iterations']} iterations; {forces.shape[0]} nodes; "
      f"vertical force now {now[:, 2].sum():.2f} N; stance feet now {plan['contacts'][0].tolist()}; "
      f"planned vx at the end {states[-1, 6]:.3f} m/s")

# A short walk (2 s of the forward scenario), its run folder kept in out_dir
out_dir = sys.argv[1] if len(sys.argv) > 1 else "runs/quickstart"
run = solo12.walk({"scenario": "forward", "duration": 2.0}, out_dir=out_dir, progress=print)
assert run.summary["error"] is None, run.summary["error"]
print(f"walk: fell {run.summary['fell']}, walked {run.summary['walked_s']:.2f} s, "
      f"v_x RMS error {run.summary['tracking']['vx']['rms_hold']:.3f} m/s, "
      f"{len(run.series['t'])} samples, final vx {run.series['vx'][-1]:.3f} m/s; files in {run.out_dir}")
