"""Solo-12 control from Python: the model and its rigid-body algorithms, the paper's centroidal MPCs
solved by DDP (penalties) or Ipopt (hard constraints), and closed-loop walks in Bullet. The short
version of python/examples/quickstart.py (the tests run both):

    import numpy as np
    import solo12
    model = solo12.Model()                          # the project's URDF
    q = model.standing_configuration()              # 19: base position, quaternion (x, y, z, w), joints
    v, a = np.zeros(model.nv), np.zeros(model.nv)   # 18 each
    tau = model.rnea(q, v, a)                       # NumPy in, NumPy out
    mpc = solo12.Mpc('footsteps', 'ipopt')          # one MPC, warm-started update after update
    x0 = np.zeros(12); x0[2] = mpc.com_height       # [p, rpy, v, ω]: standing, at rest
    feet = mpc.shoulders.copy(); feet[:, 2] = 0.0155  # 4 × 3: the feet under the shoulders, on the ground
    plan = mpc.update(x0, feet, (0.3, 0.0, 0.0))    # v* = (vx, vy, wz); {'ok', 'status', 'iterations', ...}
    plan['force_trajectory']                        # N × 4 × 3: the horizon's forces ('forces': node 0's, 4 × 3)
    run = solo12.walk({'scenario': 'forward', 'duration': 2.0})  # out_dir='...' keeps the run folder
    run.summary['tracking']['vx']['rms_hold'], run.series['vx']

Configs are the CLI's (experiments/configs/walk.yaml, ocp/configs/*.yaml) as dicts; a bad key or
value raises solo12.ConfigError (a ValueError) with the CLI's message, a bad URDF solo12.ModelError.
"""
import json
import os
import shutil
import sys
import tempfile
from typing import Callable, NamedTuple, Optional

try:  # the bindings take and give NumPy arrays; pybind11 would only import NumPy at the first array
    import numpy  # noqa: F401
except ImportError as e:
    raise ImportError(
        f"solo12 needs NumPy, which this Python ({sys.executable}) cannot import ({e}). Install it for this "
        "interpreter (python3 -m pip install numpy), or use the Python the module was built for (by default "
        "Debian's /usr/bin/python3, with Debian's NumPy: sudo apt-get install python3-numpy)", name="numpy") from e

from . import _solo12
from ._solo12 import ConfigError, Model, ModelError, data_directory, q_init

__all__ = ["ConfigError", "Model", "ModelError", "Mpc", "Walk", "data_directory", "q_init", "walk"]


class Mpc(_solo12.Mpc):
    """An MPC of the paper's Table I: variant 'linear' | 'nonlinear' | 'footsteps', solver 'ddp' |
    'ipopt' | 'al-ddp'; `ocp` overrides keys of ocp/configs/default.yaml, `settings` of
    ocp/configs/{ddp,ipopt,al_ddp}.yaml.
    update(x0, feet, reference) returns the plan as a dict: 'forces' (4 × 3, node 0's), 'force_trajectory'
    (N × 4 × 3, the horizon's), 'states' and 'reference' ((N + 1) × 12), 'footholds' ((N + 1) × 4 × 3),
    'contacts' ((N + 1) × 4), 'ok', 'status', 'iterations', 'cost', 'solve_seconds', 'model_seconds',
    'friction_violation', 'kinematic_violation'."""

    def __init__(self, variant: str = "footsteps", solver: str = "ddp", ocp: Optional[dict] = None,
                 settings: Optional[dict] = None):
        super().__init__(variant, solver, json.dumps(ocp or {}), json.dumps(settings or {}))


class Walk(NamedTuple):
    """A finished walk: summary.json as a dict, timeseries.csv as {column: NumPy array}, and the run
    folder: the `out_dir` given to walk(), or None when there was none (the temporary folder is gone)."""
    summary: dict
    series: dict
    out_dir: Optional[str]


def walk(config: Optional[dict] = None, out_dir: Optional[str] = None,
         progress: Optional[Callable[[str], None]] = None) -> Walk:
    """Runs a closed-loop walk (the config as solo12_walk's YAML, as a dict). With `out_dir` its run
    folder is written there and kept. Without, it is written to a temporary folder (solo12-walk-* in
    the temp dir) that is removed once the summary and series are read (the Walk's out_dir is then
    None), or when the walk fails before it runs (a bad config). A walk that fails while running, or
    is ended by Ctrl-C, raises a RuntimeError naming its run folder: that folder is kept, for a look.
    `progress` gets a line per simulated second."""
    if out_dir == "":
        raise ValueError("solo12.walk: out_dir is '' (a folder to keep the run in, or None for a temporary one)")
    if out_dir is not None:
        return Walk(*_walk_into(config, out_dir, progress), out_dir)
    folder = tempfile.mkdtemp(prefix="solo12-walk-")
    try:
        summary, series = _walk_into(config, folder, progress)
    except BaseException as e:
        if folder not in str(e):  # the error does not send the user to the folder: nothing to keep
            shutil.rmtree(folder)
        raise
    shutil.rmtree(folder)
    return Walk(summary, series, None)


def _walk_into(config: Optional[dict], out_dir: str, progress: Optional[Callable[[str], None]]):
    """Runs the walk into out_dir; its summary (dict) and series (arrays, in memory: not views of the files)."""
    series = _solo12._walk(json.dumps(config or {}), out_dir, progress)
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    return summary, series
