"""visforce.sweep against `visforce sweep`: the same table, whatever the thread count, resumable."""

import csv
import math

import numpy as np
import pytest

import visforce
from conftest import run_cli

# 2 grid points of the gains x 2 loops x 3 random draws of the wall's stiffness = 12 runs of Gain A
# cut to 1 s, with the certificate's columns (on a coarse region: the sweep skips the worst case,
# and the region's grid is most of a certificate's time). The grid holds YAML lists (quoted in
# sweep.csv: they hold commas) and words; the random key numbers. Seed 3 draws one negative
# stiffness (run 9): an invalid run, its fields empty and its message the problem.
SWEEP = {
    "seed": 3,
    "grid": {
        "controller.K_p": [[80, 40], [5, 2.5]],
        "controller.target_velocity": ["known", "unknown"],
    },
    "random": {"wall.stiffness[0]": {"normal": [200, 150]}},
    "runs": 3,
    "certify": True,
}
RUNS = 12
TEXT_COLUMNS = {"controller.K_p", "controller.target_velocity", "status", "message",
                "certificate.known.run_status", "certificate.unknown.run_status"}


@pytest.fixture(scope="module")
def base(scenarios):
    overrides = {"simulation.duration": 1.0, "analysis.region.n": [13, 27]}
    return visforce.Scenario.load(scenarios / "paper_l2_gain_a.yaml", overrides=overrides)


@pytest.fixture(scope="module")
def sweep_file(tmp_path_factory, base):
    """The sweep as files: base.yaml beside sweep.yaml, which names it relative to itself."""
    folder = tmp_path_factory.mktemp("sweep_file")
    (folder / "base.yaml").write_text(base.to_yaml())
    lines = ["base: base.yaml", "seed: 3", "grid:"]
    lines += ["  controller.K_p: [[80, 40], [5, 2.5]]", "  controller.target_velocity: [known, unknown]"]
    lines += ["random:", "  wall.stiffness[0]: {normal: [200, 150]}", "runs: 3", "certify: true"]
    (folder / "sweep.yaml").write_text("\n".join(lines) + "\n")
    return folder / "sweep.yaml"


@pytest.fixture(scope="module")
def cli_table(tmp_path_factory, sweep_file):
    """`visforce sweep`'s sweep.csv read with Python's csv module (RFC 4180 quoting), numbers with float()."""
    out = tmp_path_factory.mktemp("cli")
    # Run 9 is invalid: the sweep exits 4 (a row failed) with every row written.
    assert run_cli("sweep", sweep_file, "--out", out, "--threads", "2", check=False).returncode == 4
    with open(out / "sweep.csv", newline="") as f:
        rows = list(csv.reader(f))
    return {name: [row[i] for row in rows[1:]] for i, name in enumerate(rows[0])}


@pytest.fixture(scope="module")
def one_thread(sweep_file):
    return visforce.sweep(sweep_file, threads=1)


def assert_same_table(got, expected):
    """Every column identical: arrays equal element for element (NaN where both are NaN), dtypes equal."""
    assert list(got) == list(expected)
    for name in expected:
        assert got[name].dtype == expected[name].dtype, name
        if got[name].dtype == np.float64:
            assert np.array_equal(got[name], expected[name], equal_nan=True), name
        else:
            assert list(got[name]) == list(expected[name]), name


def test_the_table_is_sweep_csv(one_thread, cli_table):
    assert list(one_thread) == list(cli_table)
    assert one_thread.runs == RUNS and one_thread.resumed == 0 and one_thread.out is None
    assert one_thread["index"].dtype == np.int64
    assert list(one_thread["index"]) == list(range(RUNS))
    for name, fields in cli_table.items():
        column = one_thread[name]
        assert len(column) == RUNS, name
        if name in TEXT_COLUMNS:
            assert column.dtype == object, name
            assert list(column) == fields, name
        elif name != "index":
            # float() of the 17-digit text is exact, so equality is to the last bit.
            assert column.dtype == np.float64, name
            expected = np.array([float(v) if v != "" else math.nan for v in fields])
            assert np.array_equal(column, expected, equal_nan=True), name
    assert list(one_thread["controller.K_p"]) == ["[80, 40]"] * 6 + ["[5, 2.5]"] * 6
    assert list(one_thread["controller.target_velocity"][:6]) == ["known"] * 3 + ["unknown"] * 3
    status = list(one_thread["status"])
    assert status == ["ok"] * 9 + ["invalid"] + ["ok"] * 2
    assert one_thread["wall.stiffness[0]"][9] < 0
    assert "wall.stiffness[0]" in one_thread["message"][9]
    assert np.isnan(one_thread["V_final"][9]) and not np.isnan(one_thread["V_final"][8])
    assert one_thread["certificate.known.run_status"][9] == "" and one_thread["certificate.known.run_status"][8] == "ok"


def test_the_table_does_not_depend_on_the_thread_count(one_thread, sweep_file):
    assert_same_table(visforce.sweep(sweep_file, threads=2), one_thread)


def test_a_dict_with_a_scenario_base(one_thread, base, tmp_path):
    got = visforce.sweep({"base": base, **SWEEP}, threads=2, out=tmp_path / "dict")
    assert_same_table(got, one_thread)
    assert (tmp_path / "dict" / "sweep.yaml").exists() and (tmp_path / "dict" / "base.yaml").exists()
    assert got.out == str(tmp_path / "dict")


def test_a_dict_with_a_base_relative_to_the_current_folder(one_thread, sweep_file, monkeypatch):
    monkeypatch.chdir(sweep_file.parent)
    assert_same_table(visforce.sweep({"base": "base.yaml", **SWEEP}, threads=2), one_thread)


def test_a_dict_with_numpy_values(base):
    got = visforce.sweep({"base": base, "grid": {"controller.K_p": np.array([[80, 40], [5, 2.5]])}})
    # tolist() gives floats, written as JSON: the varied key's YAML text is theirs.
    assert list(got["controller.K_p"]) == ["[80.0, 40.0]", "[5.0, 2.5]"]
    assert list(got["status"]) == ["ok", "ok"]


def test_a_second_call_with_the_same_out_resumes(one_thread, sweep_file, tmp_path):
    first = visforce.sweep(sweep_file, threads=2, out=tmp_path)
    again = visforce.sweep(sweep_file, threads=2, out=tmp_path)
    assert (first.resumed, again.resumed, again.runs) == (0, RUNS, RUNS)
    assert_same_table(again, one_thread)


def test_shards_partition_the_table(one_thread, sweep_file):
    parts = [visforce.sweep(sweep_file, threads=2, shard=shard) for shard in ("1/5", (2, 5), "3/5", "4/5", (5, 5))]
    assert [p.runs for p in parts] == [3, 3, 2, 2, 2]
    for k, part in enumerate(parts):
        rows = one_thread["index"] % 5 == k
        assert_same_table(part, {name: column[rows] for name, column in one_thread.items()})


def test_progress_is_called_after_every_run(sweep_file):
    calls = []
    visforce.sweep(sweep_file, threads=2, progress=lambda *p: calls.append(p))
    assert [c[0] for c in calls] == list(range(1, RUNS + 1))
    assert all(c[1] == RUNS and c[2] == 0 for c in calls)


def test_an_exception_in_progress_is_raised_after_the_sweep(sweep_file, tmp_path):
    def fail(*_):
        raise KeyError("stop")

    with pytest.raises(KeyError, match="stop"):
        visforce.sweep(sweep_file, threads=2, out=tmp_path, progress=fail)
    # The sweep finished and wrote its files all the same.
    assert visforce.sweep(sweep_file, out=tmp_path).resumed == RUNS


def test_bad_arguments(sweep_file, base, tmp_path):
    with pytest.raises(ValueError, match="threads = 0"):
        visforce.sweep(sweep_file, threads=0)
    with pytest.raises(ValueError, match="shard"):
        visforce.sweep(sweep_file, shard="4/3")
    with pytest.raises(TypeError, match="shard"):
        visforce.sweep(sweep_file, shard=2)
    with pytest.raises(TypeError, match="sweep"):
        visforce.sweep(42)
    with pytest.raises(visforce.ScenarioError, match="speed: unknown key") as e:
        visforce.sweep({"base": base, "speed": 2})
    assert e.value.problems
    with pytest.raises(ValueError, match="finite"):
        visforce.sweep({"base": base, "grid": {"controller.K_p": [[math.nan, 1.0]]}})
    with pytest.raises(TypeError, match="object"):
        visforce.sweep({"base": base, "grid": {"controller.K_p": [object()]}})
    with pytest.raises(visforce.ScenarioError, match="controller.K_q"):
        visforce.sweep({"base": base, "grid": {"controller.K_q": [1, 2]}})
    # Another sweep's journal in `out` is refused, not overwritten.
    visforce.sweep({"base": base, "grid": {"controller.K_p": [[1.0, 0.1]]}}, out=tmp_path)
    with pytest.raises(ValueError, match="journal"):
        visforce.sweep(sweep_file, out=tmp_path)
