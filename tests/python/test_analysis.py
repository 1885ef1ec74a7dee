"""visforce.certify, visforce.margins and visforce.tune against the files of `visforce certify|margins|tune`."""

import json
import math
import pickle
import threading
import time

import numpy as np
import pytest

import visforce
from conftest import read_csv_exact, read_json, run_cli


def same_tree(got, expected):
    """Equal as dicts, and in the same key order: json.dumps of both is the same text (floats as
    repr, the shortest text that reads back to the same double, so equal text is equal bits)."""
    return got == expected and json.dumps(got) == json.dumps(expected)


def is_the_file(record, path):
    """`record` (a Certificate, MarginsReport or TuneResult) against the JSON file the command line
    wrote: to_dict() is the file's tree, each of its keys is an attribute, and the record survives
    a pickle round trip unchanged."""
    tree = read_json(path)
    assert same_tree(record.to_dict(), tree)
    assert_attributes(record, tree)
    pickled = pickle.dumps(record)
    assert b"visforce._analysis_results" not in pickled and b"visforce._certificate_results" not in pickled  # by name
    back = pickle.loads(pickled)
    assert type(back) is type(record) and back == record
    assert same_tree(back.to_dict(), tree)
    # The repr is one readable line naming the scenario, not the whole tree.
    assert "\n" not in repr(record) and repr(tree["scenario"]) in repr(record) and len(repr(record)) < 300
    return back


def assert_attributes(record, tree, where="record"):
    """Every key of `tree` is an attribute of `record` with its value: nested objects as records,
    lists of [re, im] as complex numbers, the rest as json.load gives them."""
    for key, value in tree.items():
        got = getattr(record, key)
        if isinstance(value, dict) and key != "resolved_scenario":
            assert_attributes(got, value, f"{where}.{key}")
        elif key.endswith("eigenvalues"):
            assert got == [complex(re, im) for re, im in value], f"{where}.{key}"
        elif isinstance(value, list) and value and isinstance(value[0], dict):
            for i, (g, v) in enumerate(zip(got, value)):
                assert_attributes(g, v, f"{where}.{key}[{i}]")
        else:
            assert got == value and type(got) is type(value), f"{where}.{key}"


def same_column(got, expected):
    """A numpy column equal to a read_csv_exact column, NaN where the file's field is empty."""
    want = np.array([math.nan if v is None else v for v in expected])
    return got.shape == want.shape and np.array_equal(got, want, equal_nan=True)


# --- certify -------------------------------------------------------------------------------------


def test_certify_equals_certificate_json(tmp_path, scenarios):
    path = scenarios / "paper_l2_gain_a.yaml"
    run_cli("certify", path, "--no-worst-case", "--out", tmp_path)
    got = visforce.certify(path, worst_case=False)
    assert isinstance(got, visforce.Certificate)
    is_the_file(got, tmp_path / "certificate.json")
    assert isinstance(got.loops.known, visforce.LoopCertificate) and got.loops.known.worst_case_probes == []
    assert got.loops.known.holds_region and not got.loops.unknown.holds_region
    assert isinstance(got.estimated.bound, visforce.EstimatedBound)
    # A Scenario is taken as well as a path, with the same result.
    assert visforce.certify(visforce.Scenario.load(path), worst_case=False) == got


# A worst-case search of three frequencies, one cycle each, on a coarse region: the probes' records.
QUICK_SEARCH = ["analysis.region.n=[13,27]", "analysis.worst_case.frequencies=3", "analysis.worst_case.cycles=1",
                "analysis.worst_case.min_duration=0.5"]


def test_certify_with_the_worst_case_search_equals_certificate_json(tmp_path, scenarios):
    path = scenarios / "paper_l2_gain_a.yaml"
    run_cli("certify", path, *[a for o in QUICK_SEARCH for a in ("--set", o)], "--out", tmp_path)
    got = visforce.certify(visforce.Scenario.load(path, overrides=QUICK_SEARCH))
    is_the_file(got, tmp_path / "certificate.json")
    probes = got.loops.known.worst_case_probes
    assert probes and all(isinstance(p, visforce.WorstCaseProbe) for p in probes)
    assert got.loops.known.worst_case_lower_bound == max(p.gain for p in probes)


# The chain's worst-case search over two frequencies of 2 s probes.
QUICK_CHAIN_SEARCH = ["analysis.worst_case.frequency_range=[0.5, 5]", "analysis.worst_case.frequencies=2",
                      "analysis.worst_case.cycles=1", "analysis.worst_case.min_duration=2"]


def test_certify_on_a_urdf_arm_equals_certificate_json(tmp_path, scenarios):
    path = scenarios / "three_link_l2_gain.yaml"
    run_cli("certify", path, *[a for o in QUICK_CHAIN_SEARCH for a in ("--set", o)], "--out", tmp_path)
    got = visforce.certify(visforce.Scenario.load(path, overrides=QUICK_CHAIN_SEARCH))
    assert isinstance(got, visforce.ChainCertificate)
    is_the_file(got, tmp_path / "certificate.json")
    known = got.loops.known
    assert isinstance(known, visforce.ChainLoopCertificate) and len(known.gamma_worst_q_region) == 3
    assert known.holds_region and len(known.worst_case_probes) == 6
    assert known.worst_case_lower_bound <= known.gamma_min_region
    assert got.region.samples == 4096 and len(got.region.joints) == 3
    # The estimated loop's two-channel certificate, at the default and at a given gamma_w.
    estimated = got.estimated
    assert isinstance(estimated, visforce.EstimatedLoopCertificate) and len(estimated.worst_q_region) == 3
    assert estimated.gamma_w_source.startswith("1.01 x") and estimated.bound.holds
    given = visforce.certify(visforce.Scenario.load(path, overrides=QUICK_CHAIN_SEARCH), worst_case=False, gamma_w=2.0)
    assert given.estimated.gamma_w == 2.0 and given.estimated.gamma_w_source == "given"


def test_certify_gamma_w_equals_the_command_line(tmp_path, scenarios):
    path = scenarios / "paper_l2_gain_a.yaml"
    run_cli("certify", path, "--no-worst-case", "--gamma-w", "7.5", "--out", tmp_path)
    got = visforce.certify(path, worst_case=False, gamma_w=7.5)
    assert got.estimated.gamma_w == 7.5 and got.estimated.gamma_w_source == "given"
    is_the_file(got, tmp_path / "certificate.json")


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_certify_refuses_a_bad_gamma_w(scenarios, bad):
    with pytest.raises(ValueError, match=r"gamma_w = .*must be finite and > 0"):
        visforce.certify(scenarios / "paper_l2_gain_a.yaml", worst_case=False, gamma_w=bad)


def test_certify_refuses_wrong_types(scenarios):
    with pytest.raises(TypeError, match="gamma_w"):
        visforce.certify(scenarios / "paper_l2_gain_a.yaml", gamma_w="2")
    with pytest.raises(TypeError, match="worst_case"):
        visforce.certify(scenarios / "paper_l2_gain_a.yaml", worst_case=None)
    with pytest.raises(TypeError, match="Scenario"):
        visforce.certify(42)


def test_certify_releases_the_gil(scenarios):
    """A Python thread keeps counting while certify computes in C++.

    The counter's count during certify is compared with its count during a sleep as long. Held, the
    GIL stops the counter for the whole C++ call but a switch interval or two at its ends (measured:
    a ratio of 0.02 to 0.03); released, the counter runs beside the call (measured: about 0.5 on two
    busy cores). 0.2 lies between with room for load either way. The run is 50 s long so that the
    call (about 0.3 s) dwarfs the switch interval (5 ms).
    """
    sc = visforce.Scenario.load(scenarios / "paper_l2_gain_a.yaml", overrides={"simulation.duration": 50.0})
    count = [0]
    stop = threading.Event()

    def counter():
        while not stop.is_set():
            count[0] += 1

    worker = threading.Thread(target=counter)
    worker.start()
    try:
        start, t0 = count[0], time.perf_counter()
        visforce.certify(sc, worst_case=False)
        during, seconds = count[0] - start, time.perf_counter() - t0
        start = count[0]
        time.sleep(seconds)
        idle = count[0] - start
    finally:
        stop.set()
        worker.join()
    assert idle > 0
    assert during / idle > 0.2, f"counter advanced {during} times during certify, {idle} during a sleep as long"


# --- margins -------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["camera_30hz", "observer_30hz"])
def test_margins_equal_margins_json_and_the_map(tmp_path, scenarios, name):
    path = scenarios / f"{name}.yaml"
    run_cli("margins", path, "--out", tmp_path)
    got = visforce.margins(path)
    assert isinstance(got, visforce.MarginsReport)
    back = is_the_file(got, tmp_path / "margins.json")
    assert isinstance(got.camera, visforce.CameraMargin) and got.stable == (got.rho < 1)
    assert (got.observer is not None) == (name == "observer_30hz")
    expected = read_csv_exact(tmp_path / "margins_map.csv")
    assert list(got.map) == list(expected)
    for column_name, column in expected.items():
        assert got.map[column_name].dtype == np.float64
        assert same_column(got.map[column_name], column), column_name
        # The map is beside the file, not in to_dict(), and pickles with the record.
        assert np.array_equal(back.map[column_name], got.map[column_name], equal_nan=True)
    assert "map" not in got.to_dict()


def test_margins_on_a_urdf_arm_equal_margins_json(tmp_path, scenarios):
    camera = ["sensing.control_rate=1000", "sensing.camera.rate=30", "sensing.camera.latency=0.033"]
    path = scenarios / "three_link_planar.yaml"
    run_cli("margins", path, *[a for o in camera for a in ("--set", o)], "--out", tmp_path)
    got = visforce.margins(visforce.Scenario.load(path, overrides=camera))
    assert isinstance(got, visforce.ChainMarginsReport) and isinstance(got, visforce.MarginsReport)
    is_the_file(got, tmp_path / "margins.json")
    assert isinstance(got.equilibrium, visforce.ChainEquilibrium) and len(got.equilibrium.q) == 3
    assert isinstance(got.self_motion, visforce.SelfMotion) and got.self_motion.dimension == 1
    assert len(got.eigenvalues) == got.self_motion.transversal_dimension == got.state_dimension - 1
    assert got.stable == (got.rho < 1) and repr(got).startswith("<visforce.ChainMarginsReport")


def test_margins_needs_a_sensing_section(scenarios):
    with pytest.raises(ValueError, match="sensing"):
        visforce.margins(scenarios / "paper_l2_gain_a.yaml")


# --- tune ----------------------------------------------------------------------------------------


# Theorem 2 checked on a 13 x 27 grid of analysis.region rather than the scenarios' 61 x 131: the
# same search (the command line's, on the same coarse region), about 20 times faster.
COARSE = "analysis.region.n=[13,27]"


def test_tune_equals_tune_json(tmp_path, scenarios):
    path = scenarios / "paper_l2_gain_a.yaml"
    run_cli("tune", path, "--set", COARSE, "--loop", "known", "--bounds", "K_xi=[1,10]", "K_p=[10,100]", "--out", tmp_path)
    sc = visforce.Scenario.load(path, overrides=[COARSE])
    got = visforce.tune(sc, loop="known", bounds={"K_xi": (1, 10), "K_p": [10, 100]})
    assert isinstance(got, visforce.TuneResult)
    back = is_the_file(got, tmp_path / "tune.json")
    assert got.after.K_p != got.before.K_p and got.bounds.K_xi == [1.0, 10.0]
    # The tuned scenario is the YAML file the command line writes beside tune.json.
    assert got.tuned.name == "paper_l2_gain_a_tuned" and got.scenario == "paper_l2_gain_a"
    assert got.tuned == visforce.Scenario.load(tmp_path / "paper_l2_gain_a_tuned.yaml") == back.tuned
    assert got.tuned["controller.K_p"] == got.after.K_p
    assert got.tradeoff is None  # no sensing: the command line writes no tradeoff.csv


def test_tune_delay_margin_equals_tune_json_and_tradeoff_csv(tmp_path, scenarios):
    path = scenarios / "camera_30hz.yaml"
    run_cli("tune", path, "--set", COARSE, "--objective", "delay_margin", "--tune-K_Fc", "--bounds", "K_Fc=[0.01,5]",
            "--target-latency", "0.05", "--out", tmp_path)
    sc = visforce.Scenario.load(path, overrides=[COARSE])
    got = visforce.tune(sc, objective="delay_margin", tune_K_Fc=True, bounds={"K_Fc": (0.01, 5)}, target_latency=0.05)
    back = is_the_file(got, tmp_path / "tune.json")
    assert got.feasible and got.after.camera_delay_margin > got.before.camera_delay_margin
    assert got.tuned == visforce.Scenario.load(tmp_path / "camera_30hz_tuned.yaml")
    assert all(np.array_equal(back.tradeoff[k], v, equal_nan=True) for k, v in got.tradeoff.items())
    expected = read_csv_exact(tmp_path / "tradeoff.csv")
    assert list(got.tradeoff) == list(expected)
    for name, column in expected.items():
        if name == "frontier":
            assert got.tradeoff[name].dtype == np.bool_
            assert list(got.tradeoff[name]) == [v == 1 for v in column]
        else:
            # tradeoff.csv holds the shortest text that reads back to each double: exact too.
            assert same_column(got.tradeoff[name], column), name


def test_tune_on_a_urdf_arm_equals_tune_json_and_tradeoff_csv(tmp_path, scenarios):
    # The three-link arm behind a 30 Hz camera, on 64 configurations of its region: each joint's gains.
    path = scenarios / "three_link_l2_gain.yaml"
    sets = ["analysis.region.samples=64", "sensing.control_rate=1000", "sensing.camera.rate=30",
            "sensing.camera.latency=0.033"]
    run_cli("tune", path, *[a for o in sets for a in ("--set", o)], "--out", tmp_path)
    got = visforce.tune(visforce.Scenario.load(path, overrides=sets))
    is_the_file(got, tmp_path / "tune.json")
    assert isinstance(got.region, visforce.ChainRegion) and got.region.samples == 64 and len(got.region.joints) == 3
    assert len(got.after.K_xi) == 3 and len(got.after.K_p) == 3
    assert got.tuned["controller.K_p"] == got.after.K_p
    assert got.tuned == visforce.Scenario.load(tmp_path / "three_link_l2_gain_tuned.yaml")
    expected = read_csv_exact(tmp_path / "tradeoff.csv")
    assert list(got.tradeoff) == list(expected) and "K_xi3" in expected and "K_p3" in expected
    for name, column in expected.items():
        if name != "frontier":
            assert same_column(got.tradeoff[name], column), name


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        ({"loop": "estimated"}, ValueError, r"loop = 'estimated': must be one of known, unknown"),
        ({"loop": 1}, TypeError, r"loop = 1"),
        ({"objective": "speed"}, ValueError, r"objective = 'speed'"),
        ({"bounds": {"K_p": (0, 10)}}, ValueError, r"bounds\['K_p'\] = \(0.0, 10.0\): must satisfy 0 < lo <= hi"),
        ({"bounds": {"K_xi": (5, 1)}}, ValueError, r"bounds\['K_xi'\]"),
        ({"bounds": {"K_xi": (1, math.inf)}}, ValueError, r"bounds\['K_xi'\]"),
        ({"bounds": {"K_xi": (1, 2, 3)}}, ValueError, r"bounds\['K_xi'\].*pair"),
        ({"bounds": {"K_xi": ("1", 2)}}, TypeError, r"bounds\['K_xi'\]"),
        ({"bounds": {"K_q": (1, 2)}}, ValueError, r"bounds\['K_q'\]: unknown gain"),
        ({"bounds": {"K_Fc": (0.1, 1)}}, ValueError, r"tune_K_Fc is False"),
        ({"bounds": [(1, 2)]}, TypeError, r"bounds"),
        ({"target_latency": -0.1}, ValueError, r"target_latency = -0.1"),
        ({"objective": "delay_margin"}, ValueError, r"sensing: missing"),
    ],
)
def test_tune_refuses_bad_options(scenarios, kwargs, error, message):
    with pytest.raises(error, match=message):
        visforce.tune(scenarios / "paper_l2_gain_a.yaml", **kwargs)


def test_tune_target_latency_within_the_scenarios_max_latency(scenarios):
    with pytest.raises(ValueError, match=r"target_latency = 5: must lie in \(0, analysis.margins.max_latency"):
        visforce.tune(scenarios / "camera_30hz.yaml", objective="delay_margin", target_latency=5.0)
