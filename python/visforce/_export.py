"""visforce.export_mjcf and visforce.plot: the files of `visforce export-mjcf` and `visforce plot`,
made by the library's own functions (the mujoco layer's export_mjcf, the report layer's plot_runs),
not by the command line."""

import os
import pathlib
from typing import List, Optional, Sequence, Union

from . import _visforce
from ._scenario_arg import ScenarioLike, as_scenario

PathLike = Union[str, "os.PathLike[str]"]

FIGURES = tuple(_visforce._figure_names())
"""The figures plot() draws, by name (docs/python.md; visforce/report/plot.hpp says what each shows)."""


def export_mjcf(scenario: ScenarioLike, path: Optional[PathLike] = None) -> str:
    """The scenario's plant as an MJCF model (MuJoCo XML), as `visforce export-mjcf` writes it.

    scenario: a Scenario, a SpatialScenario (docs/three-d.md, "On MuJoCo") or a scenario file's path. path: when given, the file the text is written
    to, through a temporary name and a rename (so a reader never sees half a file, and a failed
    write leaves nothing under the name). The model is compiled by MuJoCo before it is returned.

    Returns the MJCF text. The GIL is released while it is made. Raises ValueError for a wall with a
    tangential stiffness (which a frictionless contact cannot give), OSError when the file cannot be
    written.
    """
    if path is not None and not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"path = {path!r}: must be a str, an os.PathLike or None")
    return _visforce._export_mjcf(as_scenario(scenario, spatial=True), None if path is None else os.fspath(path))


def _names(value, name: str) -> List[str]:
    if isinstance(value, str):
        raise TypeError(f"{name} = {value!r}: must be a list of str, such as [{value!r}]")
    if not isinstance(value, Sequence) or not all(isinstance(v, str) for v in value):
        raise TypeError(f"{name} = {value!r}: must be a list of str")
    return list(value)


def plot(
    folders: Union[PathLike, Sequence[PathLike]],
    figures: Optional[Sequence[str]] = None,
    out: PathLike = ".",
    formats: Sequence[str] = ("png", "svg"),
) -> List[pathlib.Path]:
    """Draws the figures of `visforce plot` with gnuplot, through the report layer's plot_runs.

    folders
        One folder or a list of them, as `visforce run`, `certify`, `sweep`, `margins` and `tune`
        wrote them: a folder with tradeoff.csv is a tune folder, one with margins.json a margins
        folder, one with sweep.csv and no summary.json a sweep folder, anything else a run folder.
    figures
        Names from FIGURES (e.g. ["xi", "s"]); None draws every figure the folders have the data
        for, and a figure asked for without its data raises ValueError.
    out
        The folder of the figures (NAME.png, NAME.svg; arm.gif); the gnuplot scripts and their data
        go to out/gnuplot.
    formats
        "png", "svg" or both (arm is always arm.gif and arm_strobe.png).

    Returns the figure files written, in the order the command line prints them. The GIL is
    released while gnuplot draws. Raises ValueError naming the argument for an unknown figure or
    format, TypeError for a wrong type, and the library's error for a folder it cannot read.
    """
    if isinstance(folders, (str, os.PathLike)):
        folders = [folders]
    if not isinstance(folders, Sequence) or not all(isinstance(f, (str, os.PathLike)) for f in folders):
        raise TypeError(f"folders = {folders!r}: must be a folder's path or a list of them")
    if not folders:
        raise ValueError("folders = []: give at least one folder")
    names = [] if figures is None else _names(figures, "figures")
    unknown = [f for f in names if f not in FIGURES]
    if unknown:
        raise ValueError(f"figures = {unknown[0]!r}: must be one of {', '.join(FIGURES)}")
    kinds = _names(formats, "formats")
    if not kinds:
        raise ValueError("formats = []: give 'png', 'svg' or both")
    bad = [f for f in kinds if f not in ("png", "svg")]
    if bad:
        raise ValueError(f"formats = {bad[0]!r}: must be 'png' or 'svg' (arm is always animated as a gif)")
    if not isinstance(out, (str, os.PathLike)):
        raise TypeError(f"out = {out!r}: must be a folder's path")
    files = _visforce._plot([os.fspath(f) for f in folders], os.fspath(out), kinds, names)
    return [pathlib.Path(f) for f in files]
