"""visforce.export_mjcf and visforce.plot against `visforce export-mjcf` and `visforce plot`."""

import os
import pathlib

import pytest

import visforce
from conftest import run_cli

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def files_under(folder: pathlib.Path):
    """{relative path: bytes} of every file under `folder`."""
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


# --- export_mjcf ---------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["paper_stability", "vision_30hz"])
def test_export_mjcf_is_the_command_lines(tmp_path, scenarios, name):
    path = scenarios / f"{name}.yaml"
    run_cli("export-mjcf", path, "--out", tmp_path / "cli")
    text = visforce.export_mjcf(path)
    assert text.startswith("<mujoco") or text.lstrip().startswith("<")
    assert text.encode() == (tmp_path / "cli" / f"{name}.xml").read_bytes()
    # A Scenario is taken as well as a path.
    assert visforce.export_mjcf(visforce.Scenario.load(path)) == text


def test_export_mjcf_writes_the_file_it_returns(tmp_path, scenarios):
    target = tmp_path / "model.xml"
    text = visforce.export_mjcf(scenarios / "paper_stability.yaml", pathlib.PurePath(target))
    assert target.read_text() == text
    # Written through a temporary name and a rename: nothing else is left in the folder.
    assert sorted(os.listdir(tmp_path)) == ["model.xml"]


def test_export_mjcf_overrides_reach_the_model(scenarios):
    sc = visforce.Scenario.load(scenarios / "paper_stability.yaml")
    heavier = sc.with_overrides({"arm.masses": [1.0, 2.5]})
    assert visforce.export_mjcf(heavier) != visforce.export_mjcf(sc)
    assert 'mass="2.5"' in visforce.export_mjcf(heavier)


def test_export_mjcf_refuses_what_the_command_line_refuses(tmp_path, scenarios):
    sc = visforce.Scenario.load(scenarios / "paper_stability.yaml", overrides={"wall.stiffness": [200, 50]})
    done = run_cli("export-mjcf", scenarios / "paper_stability.yaml", "--set", "wall.stiffness=[200, 50]", check=False)
    assert done.returncode != 0
    with pytest.raises(ValueError, match="tangential"):
        visforce.export_mjcf(sc, tmp_path / "model.xml")
    assert not (tmp_path / "model.xml").exists()
    with pytest.raises(OSError):
        visforce.export_mjcf(scenarios / "paper_stability.yaml", tmp_path / "missing" / "model.xml")
    assert not (tmp_path / "missing").exists()
    with pytest.raises(TypeError, match="path"):
        visforce.export_mjcf(scenarios / "paper_stability.yaml", 3)


# --- plot ----------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory, scenarios):
    folder = tmp_path_factory.mktemp("runs") / "paper_stability"
    run_cli("run", scenarios / "paper_stability.yaml", "--out", folder)
    return folder


def test_plot_draws_the_command_lines_figures(tmp_path, run_folder):
    run_cli("plot", run_folder, "--figures", "xi,s", "--format", "png", "--out", tmp_path / "cli")
    files = visforce.plot(run_folder, figures=["xi", "s"], out=tmp_path / "py", formats=["png"])
    assert files == [tmp_path / "py" / "fig4_xi.png", tmp_path / "py" / "fig5_s.png"]
    for f in files:
        assert f.read_bytes().startswith(PNG_SIGNATURE)
    cli, py = files_under(tmp_path / "cli"), files_under(tmp_path / "py")
    assert sorted(cli) == sorted(py)
    # The scripts and their data are the same bytes: the same plot_runs drew both.
    for name in cli:
        if name.startswith("gnuplot/"):
            assert py[name] == cli[name], name


def test_plot_takes_a_list_and_defaults_to_every_figure_with_data(tmp_path, run_folder):
    files = visforce.plot([str(run_folder)], out=tmp_path, formats=("svg",))
    names = {f.name for f in files}
    assert {"fig4_xi.svg", "fig5_s.svg", "arm.gif"} <= names
    assert all(f.exists() for f in files)


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        ({"figures": ["speed"]}, ValueError, r"figures = 'speed': must be one of xi, s, "),
        ({"figures": "xi"}, TypeError, r"figures = 'xi': must be a list of str"),
        ({"formats": ["gif"]}, ValueError, r"formats = 'gif'"),
        ({"formats": []}, ValueError, r"formats = \[\]"),
        ({"out": 3}, TypeError, r"out = 3"),
        ({"figures": ["gamma_map"]}, ValueError, r"gamma_map"),  # asked for without a certificate
    ],
)
def test_plot_refuses_bad_arguments(tmp_path, run_folder, kwargs, error, message):
    kwargs.setdefault("out", tmp_path)
    with pytest.raises(error, match=message):
        visforce.plot(run_folder, **kwargs)


def test_plot_refuses_a_folder_it_cannot_read(tmp_path):
    with pytest.raises((ValueError, OSError), match="empty"):
        visforce.plot(tmp_path / "empty", out=tmp_path / "out")
    with pytest.raises(ValueError, match="folders"):
        visforce.plot([], out=tmp_path)


def test_figures_are_the_libraries():
    assert visforce.FIGURES[:2] == ("xi", "s") and "tradeoff" in visforce.FIGURES
