"""visforce.sweep: a sweep file (or a dict of one) run as `visforce sweep` runs it, its sweep.csv as numpy arrays."""

import contextlib
import json
import os
import tempfile
from typing import Any, Callable, Mapping, Optional, Tuple, Union

from . import _visforce

SweepLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]
Progress = Callable[[int, int, int, float], Any]


class SweepTable(dict):
    """sweep.csv as {column: numpy array}, in the file's column order: "index" as int64; "status",
    "message", the certificate's run_status columns and any grid key with a value that is not a
    number (e.g. [80, 40] or known) as object arrays of str (the YAML text for a grid value); every
    other column as float64, NaN where the file's field is empty. Each number is the file's 17-digit
    text read back, so it is the value the run computed.

    Attributes: `runs`, the rows in the table; `resumed`, how many of them were read back from the
    journal of an earlier call with the same `out` instead of being run; `elapsed` [s]; `out`, the
    output folder (None when it was a temporary one, already removed).
    """

    runs: int
    resumed: int
    elapsed: float
    out: Optional[str]


def _shard_text(shard: Union[None, str, Tuple[int, int]]) -> Optional[str]:
    if shard is None or isinstance(shard, str):
        return shard
    if isinstance(shard, tuple) and len(shard) == 2 and all(isinstance(v, int) and not isinstance(v, bool) for v in shard):
        return f"{shard[0]}/{shard[1]}"
    raise TypeError(f"shard = {shard!r}: must be \"I/N\" or a pair (I, N) of ints")


def _plain(value: Any) -> Any:
    """numpy arrays and scalars as lists and numbers, for json.dumps."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"{value!r} ({type(value).__name__}) is not a str, number, bool, list or dict")


def _write_atomically(path: str, text: str) -> None:
    """`text` into `path` through a temporary name and a rename, as every visforce output is written."""
    tmp = f"{path}.tmp.{os.getpid()}"
    try:
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.remove(tmp)
        raise


def _write_sweep_dict(spec: Mapping[str, Any], folder: str) -> str:
    """Writes the dict form as folder/sweep.yaml (JSON, which is YAML) and returns its path."""
    spec = dict(spec)
    base = spec.get("base")
    if isinstance(base, _visforce.Scenario):
        spec["base"] = "base.yaml"  # the loader resolves it against the sweep file's folder
    elif isinstance(base, (str, os.PathLike)):
        # A relative path means the current folder's, as it would anywhere else in Python.
        spec["base"] = os.path.abspath(os.fspath(base))
    try:
        text = json.dumps(spec, indent=2, allow_nan=False, default=_plain)
    except TypeError as e:
        raise TypeError(f"a sweep dict holds str, numbers, bools, lists and dicts (base: a path or a Scenario): {e}") from None
    except ValueError as e:
        raise ValueError(f"a sweep dict's numbers must be finite: {e}") from None
    if isinstance(base, _visforce.Scenario):
        _write_atomically(os.path.join(folder, "base.yaml"), base.to_yaml())
    path = os.path.join(folder, "sweep.yaml")
    _write_atomically(path, text + "\n")
    return path


def sweep(
    sweep: SweepLike,
    threads: Optional[int] = None,
    out: Union[None, str, "os.PathLike[str]"] = None,
    shard: Union[None, str, Tuple[int, int]] = None,
    progress: Optional[Progress] = None,
) -> SweepTable:
    """Runs a sweep as `visforce sweep` does and returns its sweep.csv as a SweepTable ({column: array}).

    sweep: a sweep file's path, or its content as a dict (numpy arrays and scalars allowed), e.g.
    {"base": "scenarios/paper_l2_gain_a.yaml", "grid": {"controller.K_p": [[80, 40], [5, 2.5]]}}
    with the keys of a sweep file (base, seed, grid, random, runs, certify). In a dict, a relative
    `base` is relative to the current folder, and `base` may be a Scenario; the dict is written as
    out/sweep.yaml (a Scenario as out/base.yaml) and run from there.

    threads: worker threads, >= 1; None for every core. The table does not depend on it.

    out: the output folder (sweep.csv, sweep.json, sweep.journal). A second call with the same
    sweep and `out` runs only what the first left unfinished. None: a temporary folder, removed
    once the table is read.

    shard: "I/N" or (I, N): only the runs with index % N == I - 1, as `--shard I/N`.

    progress: called as progress(done, total, resumed, elapsed) after every finished run, one call
    at a time, from whichever thread finished it; an exception it raises is raised once the sweep
    has finished and written its files.

    The GIL is released while the runs go (Ctrl-C is seen once they are done; a sweep killed with
    its process resumes from its journal when called again with the same `out`). Raises ScenarioError listing every problem of the sweep
    file (before anything runs), ValueError for a bad threads or shard, or an `out` that holds
    another sweep's journal.
    """
    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, int) or threads < 1):
        raise ValueError(f"threads = {threads!r}: must be an int >= 1, or None for every core")
    shard_text = _shard_text(shard)
    if progress is not None and not callable(progress):
        raise TypeError(f"progress = {progress!r}: must be callable or None")
    if not isinstance(sweep, (str, os.PathLike, Mapping)):
        raise TypeError(f"sweep must be a sweep file's path or a dict, not {type(sweep).__name__}")

    with tempfile.TemporaryDirectory(prefix="visforce-sweep-") if out is None else contextlib.nullcontext() as scratch:
        folder = scratch if out is None else os.fspath(out)
        if isinstance(sweep, Mapping):
            os.makedirs(folder, exist_ok=True)
            path = _write_sweep_dict(sweep, folder)
        else:
            path = os.fspath(sweep)
        columns, runs, resumed, elapsed = _visforce._sweep(path, folder, threads or 0, shard_text, progress)
    table = SweepTable(columns)
    table.runs, table.resumed, table.elapsed = runs, resumed, elapsed
    table.out = None if out is None else os.fspath(out)
    return table

