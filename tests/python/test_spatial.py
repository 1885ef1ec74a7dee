"""visforce.run and visforce.certify of a three-dimensional scenario (docs/three-d.md): the command
line's files to the last bit, the vectors' views, and the calls that refuse one so far."""

import filecmp
import os

import numpy as np
import pytest

import visforce
from conftest import read_csv_exact, read_json, run_cli

pytestmark = pytest.mark.skipif(os.environ.get("VISFORCE_WITH_URDF", "ON") != "ON",
                                reason="built without the robot layer (VISFORCE_WITH_URDF=OFF)")

SHORT = {"simulation.duration": 1, "analysis.region.starts": 4}
SHORT_SETS = [arg for key, value in SHORT.items() for arg in ("--set", f"{key}={value}")]


def bits(values):
    return np.asarray(values, dtype=np.float64).view(np.uint64)


def test_run_equals_the_command_lines_files(scenarios, tmp_path):
    path = scenarios / "panda_wall.yaml"
    run_cli("run", path, *SHORT_SETS, "--out", tmp_path / "cli")
    run = visforce.run(visforce.SpatialScenario.load(path, overrides=SHORT))
    assert run.status == "ok"
    csv = read_csv_exact(tmp_path / "cli" / "trajectory.csv")
    assert run.columns == list(csv)
    assert len(run) == 201
    for name in run.columns:
        assert np.array_equal(bits(getattr(run, name)), bits(csv[name])), name
    assert run.summary == read_json(tmp_path / "cli" / "summary.json")
    run.write(tmp_path / "py")
    for f in ("trajectory.csv", "summary.json"):
        assert filecmp.cmp(tmp_path / "cli" / f, tmp_path / "py" / f, shallow=False), f


def test_a_mujoco_run_equals_the_command_lines_files(scenarios, tmp_path):
    path = scenarios / "panda_wall.yaml"
    short = {"simulation.duration": 0.3, "simulation.plant": "mujoco"}
    run_cli("run", path, *[a for k, v in short.items() for a in ("--set", f"{k}={v}")], "--out", tmp_path / "cli")
    run = visforce.run(visforce.SpatialScenario.load(path, overrides=short))
    assert run.summary["plant"] == "mujoco"
    assert run.summary["comparison_with_analytic"]["samples_compared"] == len(run) == 61
    run.write(tmp_path / "py")
    for f in ("trajectory.csv", "summary.json"):
        assert filecmp.cmp(tmp_path / "cli" / f, tmp_path / "py" / f, shallow=False), f


def test_an_estimated_run_equals_the_command_lines_files(scenarios, tmp_path):
    path = scenarios / "panda_wall.yaml"
    sets = {"simulation.duration": 0.5, "sensing": "{camera: {rate: 30, latency: 0.033}}",
            "controller.target_velocity": "estimated", "controller.image": "predicted"}
    run_cli("run", path, *[a for k, v in sets.items() for a in ("--set", f"{k}={v}")], "--out", tmp_path / "cli")
    run = visforce.run(visforce.SpatialScenario.load(path, overrides=sets))
    assert run.columns[-6:] == ["xo_hat", "yo_hat", "zo_hat", "vxo_hat", "vyo_hat", "vzo_hat"]
    run.write(tmp_path / "py")
    for f in ("trajectory.csv", "summary.json"):
        assert filecmp.cmp(tmp_path / "cli" / f, tmp_path / "py" / f, shallow=False), f


def test_the_vectors_are_the_columns_side_by_side(scenarios):
    run = visforce.run(visforce.SpatialScenario.load(scenarios / "panda_wall.yaml", overrides=SHORT))
    assert run.s.shape == (201, 6) and run.q.shape == (201, 7) and run.F.shape == (201, 3)
    assert np.array_equal(run.s[:, 0], run.sF) and np.array_equal(run.s[:, 5], run.eRz)
    assert np.array_equal(run.F[:, 2], run.Fz) and np.array_equal(run.q[:, 6], run.q7)
    assert np.array_equal(run.e_R, run.s[:, 3:])
    with pytest.raises(ValueError):
        run.s[0, 0] = 1.0  # read-only: the run's record


def test_margins_equal_the_command_lines_margins(scenarios, tmp_path):
    path = scenarios / "panda_wall.yaml"
    sets = {"sensing": "{control_rate: 1000, camera: {rate: 30, latency: 0.033}}",
            "analysis.margins": "{n_rates: 2, n_latencies: 2, max_latency: 0.05, control_rates: [1000]}"}
    run_cli("margins", path, *[a for k, v in sets.items() for a in ("--set", f"{k}={v}")], "--out", tmp_path / "cli")
    m = visforce.margins(visforce.SpatialScenario.load(path, overrides=sets))
    assert isinstance(m, visforce.SpatialMarginsReport)
    assert m.to_dict() == read_json(tmp_path / "cli" / "margins.json")
    assert m.stable and m.self_motion.dimension == 1 and len(m.equilibrium.p_o) == 3
    assert m.map["rho"].shape == (4,)


def test_certify_equals_the_command_lines_certificate(scenarios, tmp_path):
    path = scenarios / "panda_wall.yaml"
    cli = run_cli("certify", path, *SHORT_SETS, "--out", tmp_path / "cli")
    c = visforce.certify(visforce.SpatialScenario.load(path, overrides=SHORT))
    assert isinstance(c, visforce.SpatialCertificate)
    assert c.to_dict() == read_json(tmp_path / "cli" / "certificate.json")
    assert c.holds and c.gamma == 20
    assert c.table in cli.stdout
    assert c.loops["known"]["gamma_min_run"] < c.gamma


def test_a_path_is_read_as_the_kind_of_scenario_it_holds(scenarios):
    sc = visforce.SpatialScenario.load(scenarios / "panda_wall.yaml")
    assert sc.name == "panda_wall" and sc.dof == 7
    assert sc.to_dict()["task"]["space"] == "spatial"
    with pytest.raises(visforce.ScenarioError) as e:
        visforce.Scenario.load(scenarios / "panda_wall.yaml")
    assert "task: a three-dimensional scenario" in str(e.value)
    with pytest.raises(visforce.ScenarioError) as e:
        visforce.SpatialScenario.load(scenarios / "panda_wall.yaml", overrides={"task.wall.stiffness": -1})
    assert "task.wall.stiffness = -1: must be > 0" in str(e.value)


def test_export_mjcf_writes_the_command_lines_model(scenarios, tmp_path):
    path = scenarios / "panda_wall.yaml"
    cli = run_cli("export-mjcf", path, "--out", "-")
    assert visforce.export_mjcf(path) == cli.stdout
    assert '<site name="camera_frame"' in cli.stdout


@pytest.mark.parametrize("call", ["tune", "run_many"])
def test_the_calls_that_do_not_take_one_yet_say_so(scenarios, call):
    path = scenarios / "panda_wall.yaml"
    fn = getattr(visforce, call)
    with pytest.raises(ValueError, match="does not take a three-dimensional scenario yet"):
        fn([path]) if call == "run_many" else fn(path)
