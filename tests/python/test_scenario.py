"""visforce.Scenario: the command line's reader, its rules and its messages, from Python."""

import numpy as np
import pytest

import visforce
from conftest import run_cli


def test_load_resolves_as_the_command_line_does(scenarios):
    # --dump-scenario prints the resolved scenario: the same text means the same scenario.
    for name in ("paper_stability", "paper_l2_gain_a", "camera_30hz"):
        path = scenarios / f"{name}.yaml"
        assert visforce.Scenario.load(path).to_yaml() == run_cli("run", path, "--dump-scenario").stdout


def test_overrides_are_those_of_set(scenarios):
    path = scenarios / "paper_stability.yaml"
    sc = visforce.Scenario.load(path, overrides={"controller.K_p": [5, 2.5], "simulation.plant": "mujoco",
                                                 "arm.masses[1]": 1.25})
    cli = run_cli("run", path, "--set", "controller.K_p=[5, 2.5]", "--set", "simulation.plant=mujoco",
                  "--set", "arm.masses[1]=1.25", "--dump-scenario").stdout
    assert sc.to_yaml() == cli
    # The same as a list of KEY=VALUE strings, and with numpy values.
    assert visforce.Scenario.load(path, overrides=["controller.K_p=[5, 2.5]", "simulation.plant=mujoco",
                                                   "arm.masses[1]=1.25"]) == sc
    assert visforce.Scenario.load(path, overrides={"controller.K_p": np.array([5.0, 2.5]),
                                                   "simulation.plant": "mujoco",
                                                   "arm.masses[1]": np.float64(1.25)}) == sc


def test_a_float_override_is_exact(scenarios):
    # 0.1 + 0.2 has no short decimal form; the override must carry every bit of it.
    x = 0.1 + 0.2
    sc = visforce.Scenario.load(scenarios / "paper_stability.yaml", overrides={"controller.K_xi": [x, 1e-300]})
    assert sc["controller.K_xi"] == [x, 1e-300]


def test_yaml_round_trip_and_with_overrides(scenarios):
    sc = visforce.Scenario.load(scenarios / "camera_30hz.yaml")
    assert visforce.Scenario.from_yaml(sc.to_yaml()) == sc
    changed = sc.with_overrides({"controller.K_p": [2, 1]})
    assert changed["controller.K_p"] == [2.0, 1.0]
    assert sc["controller.K_p"] != [2.0, 1.0]  # the original is unchanged: scenarios are immutable
    assert changed != sc
    assert hash(visforce.Scenario.from_yaml(sc.to_yaml())) == hash(sc)


def test_from_yaml_resolves_a_relative_base_against_the_current_directory(scenarios, monkeypatch, tmp_path):
    # The text names camera_30hz's base as a file would, but relative to the current directory.
    monkeypatch.chdir(scenarios)
    text = "base: paper_l2_gain_a.yaml\nname: camera_30hz\nsensing:\n  control_rate: 1000\n" \
           "  camera: {rate: 30, latency: 0.033}\n"
    assert visforce.Scenario.from_yaml(text) == visforce.Scenario.load(scenarios / "camera_30hz.yaml")
    monkeypatch.chdir(tmp_path)
    with pytest.raises(visforce.ScenarioError, match=r"base = paper_l2_gain_a.yaml \(in the scenario text\): "
                                                     r".*paper_l2_gain_a.yaml cannot be read"):
        visforce.Scenario.from_yaml(text)


def test_item_access_by_key_path(scenarios):
    sc = visforce.Scenario.load(scenarios / "paper_stability.yaml")
    tree = sc.to_dict()
    assert sc["wall.stiffness"] == tree["wall"]["stiffness"]
    assert sc["arm.masses[1]"] == tree["arm"]["masses"][1]
    assert sc["name"] == sc.name == "paper_stability"
    assert "wall.stiffness" in sc and "wall.stiffnes" not in sc
    with pytest.raises(KeyError, match="stiffnes.*known at wall: .*stiffness"):
        sc["wall.stiffnes"]
    with pytest.raises(KeyError, match="index 2 outside arm.masses"):
        sc["arm.masses[2]"]
    with pytest.raises(KeyError, match="index must be an integer"):
        sc["arm.masses[x]"]


def test_a_misspelt_key_raises_scenario_error_naming_it(scenarios):
    with pytest.raises(visforce.ScenarioError, match="controller.K_pp: unknown key") as caught:
        visforce.Scenario.load(scenarios / "paper_stability.yaml", overrides={"controller.K_pp": [1, 1]})
    assert isinstance(caught.value, ValueError)


def test_every_problem_at_once_with_the_command_lines_messages(scenarios):
    path = scenarios / "paper_stability.yaml"
    overrides = {"controller.K_pp": 1, "arm.masses": [-1, 1], "wall.stiffness": [0, 0]}
    with pytest.raises(visforce.ScenarioError) as caught:
        visforce.Scenario.load(path, overrides=overrides)
    cli = run_cli("validate", path, "--set", "controller.K_pp=1", "--set", "arm.masses=[-1, 1]",
                  "--set", "wall.stiffness=[0, 0]", check=False)
    assert cli.returncode == 2
    expected = [line.removeprefix("error: ") for line in cli.stderr.splitlines()]
    assert len(expected) == 3
    assert caught.value.problems == expected
    assert str(caught.value) == "\n".join(expected)


def test_a_nan_gain_is_refused(scenarios):
    with pytest.raises(visforce.ScenarioError, match=r"controller.K_p\[0\] = .nan: must be finite"):
        visforce.Scenario.load(scenarios / "paper_stability.yaml", overrides={"controller.K_p": [float("nan"), 1]})
    with pytest.raises(visforce.ScenarioError, match=r"controller.K_xi\[1\] = .inf"):
        visforce.Scenario.load(scenarios / "paper_stability.yaml", overrides={"controller.K_xi": [1, float("inf")]})


def test_bad_files_and_bad_arguments(scenarios, tmp_path):
    with pytest.raises(visforce.ScenarioError, match="cannot be read"):
        visforce.Scenario.load(tmp_path / "missing.yaml")
    with pytest.raises(visforce.ScenarioError, match="not valid YAML"):
        visforce.Scenario.from_yaml("arm: [1, 2")
    with pytest.raises(TypeError, match="override's value"):
        visforce.Scenario.load(scenarios / "paper_stability.yaml", overrides={"controller.K_p": object()})
    with pytest.raises(TypeError, match="not one str"):
        visforce.Scenario.load(scenarios / "paper_stability.yaml", overrides="controller.K_p=[1, 1]")
    with pytest.raises(TypeError):
        visforce.Scenario.load(42)


def test_pickle_round_trip(scenarios):
    import pickle

    sc = visforce.Scenario.load(scenarios / "observer_30hz.yaml")
    assert pickle.loads(pickle.dumps(sc)) == sc
