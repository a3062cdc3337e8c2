"""The Python bindings: the model and its algorithms against identities, one MPC update by each
solver, a short walk with its progress and arrays, and errors as Python exceptions with the CLI's
messages; the quickstart example and the module's docstring run as written, a Python without NumPy
is told so at import, and a walk without out_dir leaves no folder behind."""
import math
import os
import subprocess
import sys
import tempfile
import textwrap

import numpy as np
import pytest

import solo12


def scratch(name):
    root = os.environ.get("SOLO_TEST_SCRATCH") or tempfile.gettempdir()
    path = os.path.join(root, "python", name)
    os.makedirs(path, exist_ok=True)
    return path


HERE = os.path.dirname(os.path.abspath(__file__))


def child_env(**extra):
    """The environment of a child Python that imports this build's solo12 (its folder first in PYTHONPATH)."""
    env = dict(os.environ, **extra)
    root = os.path.dirname(os.path.dirname(os.path.abspath(solo12.__file__)))
    env["PYTHONPATH"] = os.pathsep.join(p for p in (root, env.get("PYTHONPATH")) if p)
    return env


@pytest.fixture(scope="module")
def model():
    return solo12.Model()


def random_state(model, seed):
    rng = np.random.default_rng(seed)
    q = model.standing_configuration(solo12.q_init() + 0.1 * rng.standard_normal(12))
    return q, rng.standard_normal(model.nv), rng.standard_normal(model.nv)


def test_the_model_is_the_projects_solo12(model):
    assert (model.nq, model.nv) == (19, 18)
    assert model.urdf.endswith("robot/models/solo12.urdf")
    assert abs(model.mass - 2.50000279) < 1e-6
    assert {"FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"} <= set(model.frames)


def test_rnea_is_m_a_plus_b_and_forward_dynamics_inverts_it(model):
    q, v, a = random_state(model, 1)
    M = model.crba(q)
    assert np.allclose(M, M.T, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    assert np.allclose(model.rnea(q, v, a), M @ a + model.nonlinear_effects(q, v), atol=1e-10)
    assert np.allclose(model.rnea(q, np.zeros(18), np.zeros(18)), model.gravity(q), atol=1e-12)
    tau = model.rnea(q, v, a)
    assert np.allclose(model.forward_dynamics(q, v, tau), a, atol=1e-9)


def test_frame_jacobian_matches_finite_differences_of_the_placement(model):
    q, _, _ = random_state(model, 2)
    J = model.frame_jacobian(q, "FL_FOOT")  # local_world_aligned: [linear; angular]
    assert J.shape == (6, 18)
    # joint columns: moving one joint by h moves the foot by J[:3, 6 + j] h
    h = 1e-7
    for j in range(12):
        dq = q.copy()
        dq[7 + j] += h
        _, p1 = model.frame_placement(dq, "FL_FOOT")
        dq[7 + j] -= 2 * h
        _, p0 = model.frame_placement(dq, "FL_FOOT")
        assert np.allclose((p1 - p0) / (2 * h), J[:3, 6 + j], atol=1e-6)
    R, p = model.frame_placement(q, "FL_FOOT")
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-12)


def test_the_standing_robot_has_its_feet_on_the_ground(model):
    q = model.standing_configuration()
    heights = [model.frame_placement(q, f"{leg}_FOOT")[1][2] for leg in ("FL", "FR", "HL", "HR")]
    assert np.allclose(heights, 0.0155, atol=1e-9)  # the foot spheres' centres, a radius above z = 0


def standing_input(mpc):
    x0 = np.zeros(12)
    x0[2] = mpc.com_height
    feet = mpc.shoulders.copy()
    feet[:, 2] = 0.0155
    return x0, feet


@pytest.mark.parametrize("solver", ["ddp", "ipopt", "al-ddp"])
def test_one_mpc_update_plans_the_weight_on_the_stance_feet(solver):
    mpc = solo12.Mpc("footsteps", solver)
    x0, feet = standing_input(mpc)
    plan = mpc.update(x0, feet, (0.0, 0.0, 0.0))
    assert plan["ok"], plan["status"]
    assert plan["iterations"] > 0 and plan["model_seconds"] > 0
    N = plan["states"].shape[0] - 1
    assert plan["states"].shape == (N + 1, 12) and plan["footholds"].shape == (N + 1, 4, 3)
    assert plan["force_trajectory"].shape == (N, 4, 3) and plan["contacts"].shape == (N + 1, 4)
    # the trot's first pair (FL + HR) carries the weight; the swing feet none
    stance = plan["contacts"][0]
    assert list(stance) == [True, False, False, True]
    weight = 2.50000279 * 9.81
    assert abs(plan["forces"][:, 2].sum() - weight) < 0.05 * weight
    assert np.all(plan["forces"][~stance] == 0.0)
    if solver != "ddp":  # the constraints held: the pyramid and the kinematic limit met
        assert plan["friction_violation"] <= 1e-6 and plan["kinematic_violation"] <= 1e-8


def test_the_constrained_ddp_holds_the_cone_where_the_penalty_crosses_it():
    # 0.3 m/s from rest (linear): the first pair pushes on the pyramid's edge; the augmented
    # Lagrangian holds it, to its violation tolerance, where the penalty crosses it
    plans = {}
    for solver in ("ddp", "al-ddp"):
        mpc = solo12.Mpc("linear", solver, settings={"max_iterations": 200} if solver == "al-ddp" else None)
        x0, feet = standing_input(mpc)
        plans[solver] = mpc.update(x0, feet, (0.3, 0.0, 0.0))
    assert plans["al-ddp"]["ok"] and plans["al-ddp"]["status"] == "converged"
    assert plans["al-ddp"]["friction_violation"] <= 1e-7
    assert plans["ddp"]["friction_violation"] > 1e-7
    with pytest.raises(solo12.ConfigError, match="penalty_growth"):
        solo12.Mpc("linear", "al-ddp", settings={"penalty_growth": 0.5})


def test_ddp_and_ipopt_on_the_same_problem_differ_only_where_the_cone_binds():
    def plans(reference):
        out = []
        for solver in ("ddp", "ipopt"):
            mpc = solo12.Mpc("linear", solver)
            x0, feet = standing_input(mpc)
            out.append(mpc.update(x0, feet, reference))
        return out
    # standing: no constraint binds, the two solve the same QP (to Ipopt's tolerance)
    ddp, ipopt = plans((0.0, 0.0, 0.0))
    assert np.abs(ddp["forces"] - ipopt["forces"]).max() < 0.05
    # starting at 0.3 m/s the first pair pushes on the friction pyramid's edge: the penalty form
    # crosses it (slightly), the hard constraint holds it exactly
    ddp, ipopt = plans((0.3, 0.0, 0.0))
    assert ipopt["friction_violation"] == 0.0
    assert ddp["friction_violation"] > 1e-7


def test_a_walk_reports_progress_and_gives_its_summary_and_series():
    lines = []
    run = solo12.walk({"scenario": "forward", "duration": 1.5, "controller": {"variant": "footsteps"}},
                      scratch("walk"), progress=lines.append)
    assert len(lines) >= 1 and "t =" in lines[0]
    assert run.summary["fell"] is False
    assert run.summary["error"] is None
    t = run.series["t"]
    assert isinstance(t, np.ndarray) and t.dtype == np.float64
    assert len(t) == len(run.series["vx"]) > 1000
    assert np.all(np.diff(t) > 0)
    assert os.path.exists(os.path.join(run.out_dir, "timeseries.csv"))


def test_bad_input_raises_with_the_clis_message():
    with pytest.raises(solo12.ConfigError, match="unknown key 'scenaro'"):
        solo12.walk({"scenaro": "forward"}, scratch("bad"))
    with pytest.raises(solo12.ConfigError, match="controller.mpc_budget"):
        solo12.walk({"controller": {"mpc_budget": -1}}, scratch("bad"))
    with pytest.raises(ValueError, match="heuristic"):  # ConfigError is a ValueError
        solo12.Mpc("linear", "ddp", ocp={"heuristic": "raibert"})
    with pytest.raises(solo12.ConfigError, match="solver"):
        solo12.Mpc("linear", "osqp")
    with pytest.raises(ValueError, match="unknown MPC variant|variant"):
        solo12.Mpc("quadratic", "ddp")
    bad = os.path.join(scratch("bad"), "broken.urdf")
    with open(bad, "w") as f:
        f.write("<robot name='x'><link name='a'>")
    with pytest.raises(solo12.ModelError, match="broken.urdf"):
        solo12.Model(bad)
    mpc = solo12.Mpc()
    x0, feet = standing_input(mpc)
    x0[0] = math.nan
    with pytest.raises(solo12.ConfigError, match="non-finite"):
        mpc.update(x0, feet, (0.0, 0.0, 0.0))


def test_the_bindings_study_notebook_runs():
    """notebooks-export/python-bindings-study.ipynb, executed headless on its short version."""
    import shutil
    import subprocess
    here = os.path.dirname(os.path.abspath(__file__))
    source = os.path.join(here, "..", "..", "notebooks-export", "python-bindings-study.ipynb")
    out = scratch("notebook")
    shutil.copy(source, out)
    env = dict(os.environ, SOLO12_NOTEBOOK_SHORT="1",
               PYTHONPATH=os.path.dirname(os.path.dirname(os.path.abspath(solo12.__file__))))
    result = subprocess.run(["jupyter", "nbconvert", "--to", "notebook", "--execute", "--output", "executed",
                             os.path.join(out, "python-bindings-study.ipynb")], env=env, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr[-3000:]
    import json
    with open(os.path.join(out, "executed.ipynb")) as f:
        nb = json.load(f)
    outputs = [o for c in nb["cells"] if c["cell_type"] == "code" for o in c["outputs"]]
    assert sum(o.get("output_type") == "display_data" and "image/png" in o.get("data", {}) for o in outputs) == 2
    assert not any(o.get("output_type") == "error" for o in outputs)


def test_the_quickstart_example_runs_as_written():
    """python/examples/quickstart.py, run as a user would (its own process), its walk kept in the folder given."""
    import shutil
    out = scratch("quickstart")
    shutil.rmtree(out)
    example = os.path.join(HERE, "..", "examples", "quickstart.py")
    result = subprocess.run([sys.executable, example, out], env=child_env(), capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-3000:]
    assert "rnea at rest" in result.stdout and "plan: " in result.stdout
    assert "walk: fell False" in result.stdout, result.stdout[-2000:]
    for f in ("summary.json", "timeseries.csv", "config.yaml"):
        assert os.path.exists(os.path.join(out, f)), f


def test_the_module_docstring_runs_as_written(tmp_path, monkeypatch):
    """The indented lines of solo12's docstring, executed as they stand (its walk's temporary folder in tmp_path)."""
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    monkeypatch.setattr(tempfile, "tempdir", None)  # gettempdir() reads TMPDIR again
    code = textwrap.dedent("\n".join(line for line in solo12.__doc__.splitlines() if line.startswith("    ")))
    assert "mpc.update(x0, feet" in code and "solo12.walk(" in code
    names = {}
    exec(compile(code, "solo12.__doc__", "exec"), names)
    assert names["plan"]["ok"], names["plan"]["status"]
    assert names["plan"]["force_trajectory"].shape[1:] == (4, 3)
    assert names["run"].summary["error"] is None


def test_without_numpy_the_import_fails_naming_numpy_and_how_to_install_it():
    hide_numpy = textwrap.dedent("""
        import sys
        class HideNumpy:  # as if NumPy were not installed
            def find_spec(self, name, path=None, target=None):
                if name == "numpy" or name.startswith("numpy."):
                    raise ModuleNotFoundError(f"No module named {name!r}", name=name)
        sys.meta_path.insert(0, HideNumpy())
        import solo12
        """)
    result = subprocess.run([sys.executable, "-c", hide_numpy], env=child_env(), capture_output=True, text=True, timeout=60)
    assert result.returncode != 0, "import solo12 succeeded without NumPy"
    last = result.stderr.strip().splitlines()[-1]
    assert last.startswith("ImportError: solo12 needs NumPy"), result.stderr[-2000:]
    assert "python3-numpy" in last and "pip install numpy" in last


def test_a_walk_without_out_dir_leaves_no_folder_behind(tmp_path, monkeypatch):
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    monkeypatch.setattr(tempfile, "tempdir", None)
    run = solo12.walk({"scenario": "stand", "duration": 0.3})
    assert run.out_dir is None
    assert run.summary["error"] is None and run.summary["walked_s"] > 0.25
    assert len(run.series["t"]) > 100 and np.all(np.isfinite(run.series["t"]))  # in memory, the files gone
    assert not list(tmp_path.glob("solo12-walk-*"))
    with pytest.raises(solo12.ConfigError):  # a walk refused before it runs removes its folder too
        solo12.walk({"scenaro": "stand"})
    assert not list(tmp_path.glob("solo12-walk-*"))

    def stop(line):
        raise ValueError("stopped by the test")
    with pytest.raises(RuntimeError, match="stopped by the test") as failed:  # failed while running:
        solo12.walk({"scenario": "stand", "duration": 2.0}, progress=stop)  # the folder it names is kept
    left = list(tmp_path.glob("solo12-walk-*"))
    assert len(left) == 1 and str(left[0]) in str(failed.value)
    assert (left[0] / "summary.json").exists()
    with pytest.raises(ValueError, match="out_dir is ''"):
        solo12.walk({"scenario": "stand"}, "")
    kept = str(tmp_path / "kept")  # with out_dir the folder stays
    assert solo12.walk({"scenario": "stand", "duration": 0.3}, kept).out_dir == kept
    assert os.path.exists(os.path.join(kept, "timeseries.csv"))
