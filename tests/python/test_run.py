"""visforce.run and visforce.run_many: the command line's run, to the last bit."""

import errno
import filecmp
import os
import subprocess
import sys

import numpy as np
import pytest

import visforce
from conftest import read_csv_exact, read_json, run_cli

# The optional layers of the build under test (tests/python/CMakeLists.txt sets these).
needs_mujoco = pytest.mark.skipif(os.environ.get("VISFORCE_WITH_MUJOCO", "ON") != "ON",
                                  reason="built without the mujoco layer (VISFORCE_WITH_MUJOCO=OFF)")
needs_vision = pytest.mark.skipif(os.environ.get("VISFORCE_WITH_VISION", "ON") != "ON",
                                  reason="built without the vision layer (VISFORCE_WITH_VISION=OFF)")

needs_urdf = pytest.mark.skipif(os.environ.get("VISFORCE_WITH_URDF", "ON") != "ON",
                                reason="built without the robot layer (VISFORCE_WITH_URDF=OFF)")

# The paper's three scenarios and a sampled-data one (1 kHz controller, 30 Hz camera with latency).
PARITY = ["paper_stability", "paper_l2_gain_a", "paper_l2_gain_b", "camera_30hz"]


def bits(values):
    """The float64 bit patterns: equal bits, not merely equal values (and NaN-safe)."""
    return np.asarray(values, dtype=np.float64).view(np.uint64)


@pytest.mark.parametrize("name", PARITY)
def test_every_column_and_the_summary_equal_the_command_lines(name, scenarios, tmp_path):
    path = scenarios / f"{name}.yaml"
    run_cli("run", path, "--out", tmp_path / "cli", check=False)  # exit 3 when an assumption broke
    csv = read_csv_exact(tmp_path / "cli" / "trajectory.csv")
    run = visforce.run(path)
    assert run.columns == list(csv)
    assert len(run) == len(csv["t"]) > 1000
    for column in run.columns:
        np.testing.assert_array_equal(bits(getattr(run, column)), bits(csv[column]), err_msg=column)
    assert run.summary == read_json(tmp_path / "cli" / "summary.json")
    assert run.events == run.summary["events"]


@needs_urdf
def test_a_urdf_arms_run_is_the_command_lines_to_the_last_bit(scenarios, tmp_path):
    path = scenarios / "three_link_planar.yaml"
    run_cli("run", path, "--out", tmp_path / "cli", "--set", "simulation.duration=1")
    csv = read_csv_exact(tmp_path / "cli" / "trajectory.csv")
    run = visforce.run(visforce.Scenario.load(path, overrides={"simulation.duration": 1}))
    assert run.columns == list(csv)
    assert "q3" in run.columns and "xc" in run.columns
    assert len(run) == 1001
    for column in run.columns:
        np.testing.assert_array_equal(bits(getattr(run, column)), bits(csv[column]), err_msg=column)
    # The joint vectors have one entry per joint; the task's vectors stay pairs.
    assert run.q.shape == (1001, 3) and run.tau.shape == (1001, 3)
    np.testing.assert_array_equal(bits(run.q[:, 2]), bits(csv["q3"]))
    assert run.s.shape == (1001, 2) and run.p_wc.shape == (1001, 2)
    np.testing.assert_array_equal(bits(run.p_wc[:, 1]), bits(csv["y"]))
    with pytest.raises(ValueError, match="read-only"):
        run.q[0, 0] = 1.0
    assert run.summary == read_json(tmp_path / "cli" / "summary.json")
    assert run.status == "ok" and run.events == []
    run.write(tmp_path / "py")
    assert filecmp.cmp(tmp_path / "cli" / "trajectory.csv", tmp_path / "py" / "trajectory.csv", shallow=False)


@pytest.mark.parametrize("name", ["paper_stability", "camera_30hz"])
def test_write_gives_the_command_lines_files(name, scenarios, tmp_path):
    path = scenarios / f"{name}.yaml"
    run_cli("run", path, "--out", tmp_path / "cli", check=False)
    visforce.run(visforce.Scenario.load(path)).write(tmp_path / "py")
    assert sorted(p.name for p in (tmp_path / "py").iterdir()) == ["summary.json", "trajectory.csv"]
    assert filecmp.cmp(tmp_path / "cli" / "trajectory.csv", tmp_path / "py" / "trajectory.csv", shallow=False)
    # summary.json records the version of the program that ran: the same build here.
    assert filecmp.cmp(tmp_path / "cli" / "summary.json", tmp_path / "py" / "summary.json", shallow=False)


def test_a_write_that_fails_is_an_oserror_naming_the_file_and_leaves_nothing(scenarios, tmp_path):
    # A file-size limit smaller than trajectory.csv (about 2 MB here) and larger than summary.json,
    # in a child interpreter so that the limit ends with it; SIGXFSZ ignored, so write() fails.
    code = (
        "import resource, signal, sys, visforce\n"
        "signal.signal(signal.SIGXFSZ, signal.SIG_IGN)\n"
        "run = visforce.run(sys.argv[1])\n"
        "resource.setrlimit(resource.RLIMIT_FSIZE, (100000, 100000))\n"
        "try:\n"
        "    run.write(sys.argv[2])\n"
        "except OSError as e:\n"
        "    print(e.filename)\n"
        "    print(e.errno)\n"
    )
    out = tmp_path / "out"
    child = subprocess.run([sys.executable, "-c", code, str(scenarios / "paper_stability.yaml"), str(out)],
                           capture_output=True, text=True, env=os.environ, check=True)
    filename, error = child.stdout.splitlines()[:2]
    assert filename == str(out / "trajectory.csv")
    assert int(error) == errno.EFBIG
    assert [p.name for p in out.iterdir()] == []


@needs_mujoco
def test_the_mujoco_plant_from_python_equals_the_command_lines(scenarios, tmp_path):
    path = scenarios / "paper_stability.yaml"
    overrides = {"simulation.plant": "mujoco", "simulation.duration": 2.0}
    run_cli("run", path, "--set", "simulation.plant=mujoco", "--set", "simulation.duration=2.0",
            "--out", tmp_path, check=False)
    run = visforce.run(visforce.Scenario.load(path, overrides=overrides))
    csv = read_csv_exact(tmp_path / "trajectory.csv")
    for column in run.columns:
        np.testing.assert_array_equal(bits(getattr(run, column)), bits(csv[column]), err_msg=column)
    assert run.summary == read_json(tmp_path / "summary.json")


def test_arrays_are_read_only_views_of_the_runs_samples(scenarios):
    run = visforce.run(scenarios / "camera_30hz.yaml")
    # Views, not copies: no array owns its data, and a column's stride is that of one sample.
    assert not run.Fx.flags.owndata and not run.q.flags.owndata
    assert run.Fx.dtype == np.float64 and run.Fx.strides[0] == run.q.strides[0] > 8
    assert run.q.shape == (len(run), 2)
    np.testing.assert_array_equal(bits(run.q), bits(np.column_stack([run.q1, run.q2])))
    np.testing.assert_array_equal(bits(run.s_used[:, 1]), bits(run.s2_used))
    with pytest.raises(ValueError, match="read-only"):
        run.Fx[0] = 0.0
    with pytest.raises(ValueError, match="read-only"):
        run.q[0, 1] = 0.0
    # run.data is the one copy: every column, packed.
    assert run.data.shape == (len(run.columns), len(run)) and run.data.flags.c_contiguous
    np.testing.assert_array_equal(bits(run.data[run.columns.index("cy")]), bits(run.cy))
    assert list(run.as_dict()) == run.columns
    with pytest.raises(AttributeError, match="no column or attribute 'Fz'"):
        run.Fz
    assert not hasattr(visforce.run(scenarios / "paper_stability.yaml"), "s_used")  # a continuous run has none
    assert "frame_age" in dir(run)


def test_a_view_keeps_its_run_alive(scenarios):
    import gc

    expected = visforce.run(scenarios / "paper_stability.yaml").Fx.copy()
    Fx = visforce.run(scenarios / "paper_stability.yaml").Fx  # the Run itself is gone at once
    q = visforce.run(scenarios / "paper_stability.yaml").q
    gc.collect()
    visforce.run(scenarios / "paper_l2_gain_a.yaml")  # reuses freed memory, were the samples freed
    np.testing.assert_array_equal(bits(Fx), bits(expected))
    assert np.isfinite(q).all()


def test_a_failing_assumption_is_a_status_not_an_exception(scenarios):
    # With these gains paper_stability passes near a singular configuration (Assumption 1's monitor).
    run = visforce.run(visforce.Scenario.load(scenarios / "paper_stability.yaml",
                                              overrides={"controller.K_p": [5, 2.5]}))
    assert run.status == run.summary["status"] == "assumption_violated"
    assert run.events and run.events[0]["kind"] == "jacobian_near_singular"
    assert run.events == run.summary["events"]


@needs_vision
def test_no_gl_context_raises_rendering_unavailable_from_run_and_run_many(scenarios):
    # In a process of its own: the GL backend is chosen once per process. run_many raises the
    # failure of its second scenario after the others have run.
    code = (
        "import visforce, sys\n"
        f"sc = visforce.Scenario.load({str(scenarios / 'vision_30hz.yaml')!r})\n"
        f"good = visforce.Scenario.load({str(scenarios / 'paper_stability.yaml')!r})\n"
        "for call in (lambda: visforce.run(sc), lambda: visforce.run_many([good, sc, good], threads=2)):\n"
        "    try:\n        call()\n        sys.exit(1)\n"
        "    except visforce.RenderingUnavailable as e:\n        print(e)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=dict(os.environ, VISFORCE_GL="bogus"))
    assert done.returncode == 0, done.stderr
    assert done.stdout.count("VISFORCE_GL = bogus: must be egl or osmesa") == 2, done.stdout


def test_not_a_scenario_is_a_type_error():
    with pytest.raises(TypeError, match="visforce.Scenario or a scenario file"):
        visforce.run(3.5)
    with pytest.raises(TypeError):
        visforce.run_many([3.5])


def test_run_many_is_in_input_order_and_independent_of_threads(scenarios):
    base = visforce.Scenario.load(scenarios / "paper_l2_gain_a.yaml", overrides={"simulation.duration": 2.0})
    grid = [base.with_overrides({"controller.K_p": [k, k / 2]}) for k in (0.5, 1.0, 2.0, 4.0, 8.0)]
    one = visforce.run_many(grid, threads=1)
    two = visforce.run_many(grid, threads=2)
    every = visforce.run_many(grid)
    for i, sc in enumerate(grid):
        alone = visforce.run(sc)
        for many in (one, two, every):
            assert many[i].scenario == sc
            np.testing.assert_array_equal(bits(many[i].data), bits(alone.data))
            assert many[i].summary == alone.summary
    with pytest.raises(ValueError, match="threads = 0"):
        visforce.run_many(grid, threads=0)
